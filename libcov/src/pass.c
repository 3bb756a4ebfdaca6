/*
 * pass.c — one look per cell per pass (see pass.h for the geometry).
 */
#include "libcov/pass.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "libcov/frames.h"
#include "look_internal.h"

#define PI 3.14159265358979323846

int cov_levels_equal(const cov_levels_t *a, const cov_levels_t *b) {
    if (a->k != b->k)
        return 0;
    for (int i = 0; i < a->k; i++)
        if (a->w[i] != b->w[i])
            return 0;
    return 1;
}

cov_status_t cov_pass_validate(const cov_pose_sample_t *s, size_t n, size_t *bad_index) {
    if (!s && n > 0)
        return COV_EINVAL;
    for (size_t i = 0; i < n; i++) {
        const cov_pose_sample_t *p = &s[i];
        double xx = p->cov_xx_m2, xy = p->cov_xy_m2, yy = p->cov_yy_m2;
        int ok = isfinite(p->x_m) && isfinite(p->y_m) && isfinite(p->heading_rad) && isfinite(xx) &&
                 isfinite(xy) && isfinite(yy) && xx >= 0.0 && yy >= 0.0 &&
                 xx * yy - xy * xy >= -1e-9 * (xx * yy + 1e-300) &&
                 (i == 0 || p->utime >= s[i - 1].utime);
        if (!ok) {
            if (bad_index)
                *bad_index = i;
            return COV_EINVAL;
        }
    }
    return COV_OK;
}

static double wrap_pi(double a) {
    a = fmod(a + PI, 2.0 * PI);
    if (a < 0.0)
        a += 2.0 * PI;
    return a - PI;
}

/* Largest eigenvalue of a 2x2 symmetric matrix. */
static double max_eig(double xx, double xy, double yy) {
    double m = 0.5 * (xx + yy), d = sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
    return m + d;
}

cov_status_t cov_pass_axis_from_samples(const cov_pose_sample_t *s, size_t n,
                                        cov_pass_axis_t *axis) {
    if (!s || n < 1 || !axis)
        return COV_EINVAL;
    double dx = s[n - 1].x_m - s[0].x_m, dy = s[n - 1].y_m - s[0].y_m;
    double len = hypot(dx, dy);
    if (!isfinite(len))
        return COV_EINVAL;
    if (len > 1e-6) {
        axis->x0_m = s[0].x_m;
        axis->y0_m = s[0].y_m;
        axis->ux = dx / len;
        axis->uy = dy / len;
        return COV_OK;
    }
    return cov_pass_axis_from_heading(s[0].x_m, s[0].y_m, s[0].heading_rad, axis);
}

cov_status_t cov_pass_axis_from_heading(double x_m, double y_m, double heading_rad,
                                        cov_pass_axis_t *axis) {
    if (!axis || !isfinite(x_m) || !isfinite(y_m) || !isfinite(heading_rad))
        return COV_EINVAL;
    axis->x0_m = x_m;
    axis->y0_m = y_m;
    axis->ux = sin(heading_rad);
    axis->uy = cos(heading_rad);
    return COV_OK;
}

double cov_pass_along_m(const cov_pass_axis_t *axis, double x_m, double y_m) {
    return axis->ux * (x_m - axis->x0_m) + axis->uy * (y_m - axis->y0_m);
}

cov_status_t cov_pass_span_m(const cov_pose_sample_t *s, size_t n, const cov_pass_axis_t *axis,
                             double *a_first_m, double *a_last_m) {
    if (!s || n < 1 || !axis)
        return COV_EINVAL;
    double first = cov_pass_along_m(axis, s[0].x_m, s[0].y_m), last = first;
    for (size_t i = 1; i < n; i++) {
        double a = cov_pass_along_m(axis, s[i].x_m, s[i].y_m);
        if (a > last)
            last = a;
    }
    if (a_first_m)
        *a_first_m = first;
    if (a_last_m)
        *a_last_m = last;
    return COV_OK;
}

cov_status_t cov_pass_traverse(const cov_grid_config_t *geom, double reach_m,
                               const cov_pose_sample_t *s, size_t n, cov_pass_visit_fn fn,
                               void *ctx) {
    if (cov_pass_validate(s, n, NULL) != COV_OK)
        return COV_EINVAL;
    if (n < 2)
        return (geom && fn) ? COV_OK : COV_EINVAL;
    cov_pass_axis_t axis;
    if (cov_pass_axis_from_samples(s, n, &axis) != COV_OK)
        return COV_EINVAL;
    return cov_pass_traverse_range(geom, reach_m, s, n, &axis, -INFINITY, INFINITY, fn, ctx);
}

/* Optional pre-filter of traverse(): called with the cells ix0..ix1 of row iy
 * (once per row with the row's whole range, then per cell with ix0 = ix1)
 * before any pose is interpolated; non-zero means "none of these cells needs
 * a visit" (the visitor would do nothing with them). Pure speed: the visits
 * made are the same subset, in the same order, with the same (mu, sigma). */
typedef int (*skip_fn)(void *ctx, int32_t ix0, int32_t ix1, int32_t iy);

/* Inlined into each caller, so that the pass kernel's visitor (a constant
 * function pointer there) is inlined into the cell loop: pure speed. */
static inline __attribute__((always_inline)) cov_status_t
traverse(const cov_grid_config_t *geom, double reach_m, const cov_pose_sample_t *s, size_t n,
         const cov_pass_axis_t *axis, double a_from_m, double a_to_m, cov_pass_visit_fn fn,
         skip_fn skip, void *ctx);

cov_status_t cov_pass_traverse_range(const cov_grid_config_t *geom, double reach_m,
                                     const cov_pose_sample_t *s, size_t n,
                                     const cov_pass_axis_t *axis, double a_from_m, double a_to_m,
                                     cov_pass_visit_fn fn, void *ctx) {
    return traverse(geom, reach_m, s, n, axis, a_from_m, a_to_m, fn, NULL, ctx);
}

static inline cov_status_t traverse(const cov_grid_config_t *geom, double reach_m,
                                    const cov_pose_sample_t *s, size_t n,
                                    const cov_pass_axis_t *axis, double a_from_m, double a_to_m,
                                    cov_pass_visit_fn fn, skip_fn skip, void *ctx) {
    if (!geom || !fn || !axis || !isfinite(reach_m) || reach_m < 0.0 || !(geom->cell_m > 0.0) ||
        isnan(a_from_m) || isnan(a_to_m) || !isfinite(axis->x0_m) || !isfinite(axis->y0_m) ||
        !isfinite(axis->ux) || !isfinite(axis->uy) || fabs(hypot(axis->ux, axis->uy) - 1.0) > 1e-9)
        return COV_EINVAL;
    if (cov_pass_validate(s, n, NULL) != COV_OK)
        return COV_EINVAL;
    if (n < 2)
        return COV_OK;

    const double ux = axis->ux, uy = axis->uy;
    const double ex = uy, ey = -ux;
    const double x0 = axis->x0_m, y0 = axis->y0_m;

    /* Keep the samples that advance along the leg. */
    size_t *keep = malloc(n * sizeof *keep);
    double *a = malloc(n * sizeof *a);
    if (!keep || !a) {
        free(keep);
        free(a);
        return COV_ENOMEM;
    }
    size_t m = 0;
    double emin = INFINITY, emax = -INFINITY, smax2 = 0.0, cos_min = 1.0;
    for (size_t i = 0; i < n; i++) {
        double ai = cov_pass_along_m(axis, s[i].x_m, s[i].y_m);
        if (m > 0 && !(ai > a[m - 1]))
            continue;
        keep[m] = i;
        a[m] = ai;
        m++;
        double ei = ex * (s[i].x_m - x0) + ey * (s[i].y_m - y0);
        if (ei < emin)
            emin = ei;
        if (ei > emax)
            emax = ei;
        double l = max_eig(s[i].cov_xx_m2, s[i].cov_xy_m2, s[i].cov_yy_m2);
        if (l > smax2)
            smax2 = l;
        /* cos of the angle between the sample's heading and the axis */
        double c = fabs(sin(s[i].heading_rad) * ux + cos(s[i].heading_rad) * uy);
        if (c < cos_min)
            cos_min = c;
    }
    cov_status_t st = COV_OK;
    if (m < 2)
        goto done;

    /* Band in leg coordinates: a in [a0, a1), e in [e0, e1]. A looked cell c
     * and its interpolated pose p share the same a, so c - p is normal to the
     * axis and |e(c) - e(p)| = |mu| / cos(theta), theta the heading's angle to
     * the axis: the band is widened by that factor (capped at 4, i.e. 75 deg;
     * beyond it cells may be left out, which errs toward less coverage). */
    if (cos_min < 0.25)
        cos_min = 0.25;
    const double ext = (reach_m + COV_LOOK_TAIL_SIGMAS * sqrt(smax2)) / cos_min + 1.0;
    const double a0 = a[0] > a_from_m ? a[0] : a_from_m;
    const double a1 = a[m - 1] < a_to_m ? a[m - 1] : a_to_m;
    if (!(a0 < a1))
        goto done;
    const double e0 = emin - ext, e1 = emax + ext;
    const double cell = geom->cell_m;

    /* Bounding box of the band's corners -> rows. */
    double cy[4], cxs[4];
    const double ca[4] = {a0, a1, a1, a0}, ce[4] = {e0, e0, e1, e1};
    double ymin = INFINITY, ymax = -INFINITY;
    for (int i = 0; i < 4; i++) {
        cxs[i] = x0 + ca[i] * ux + ce[i] * ex;
        cy[i] = y0 + ca[i] * uy + ce[i] * ey;
        if (cy[i] < ymin)
            ymin = cy[i];
        if (cy[i] > ymax)
            ymax = cy[i];
    }
    (void)cxs;
    double fy0 = floor((ymin - geom->origin_y_m) / cell - 0.5);
    double fy1 = ceil((ymax - geom->origin_y_m) / cell - 0.5);
    if (fy0 < 0.0)
        fy0 = 0.0;
    if (fy1 > (double)geom->height_cells - 1)
        fy1 = (double)geom->height_cells - 1;
    /* A band wholly outside the grid: nothing to visit (and fy0 may be too
     * large for an int32_t, so never cast it). */
    if (!(fy0 <= fy1))
        goto done;

    /* Per-traversal caches; every cached value is the same function of its
     * key as the uncached computation, so results do not depend on the order
     * or the range of the traversal (cov_pass_apply_range stays bit-exact). */
    size_t seg_j = (size_t)-1;
    double seg_dpsi = 0.0, seg_inv = 0.0, last_psi = NAN, nx = 0.0, ny = 0.0;
    for (int32_t iy = (int32_t)fy0; (double)iy <= fy1; iy++) {
        const double yc = geom->origin_y_m + ((double)iy + 0.5) * cell;
        /* x-interval of the row inside the band: intersect the two slabs
         * a0 <= ux (x-x0) + uy (yc-y0) <= a1 and e0 <= ex (x-x0) + ey (yc-y0) <= e1 */
        double xl = -INFINITY, xh = INFINITY;
        const double coef[2] = {ux, ex}, off[2] = {uy * (yc - y0), ey * (yc - y0)};
        const double lo[2] = {a0, e0}, hi[2] = {a1, e1};
        int empty = 0;
        for (int k = 0; k < 2; k++) {
            if (fabs(coef[k]) < 1e-12) {
                if (off[k] < lo[k] || off[k] > hi[k])
                    empty = 1;
                continue;
            }
            double p = (lo[k] - off[k]) / coef[k] + x0, q = (hi[k] - off[k]) / coef[k] + x0;
            if (p > q) {
                double t = p;
                p = q;
                q = t;
            }
            if (p > xl)
                xl = p;
            if (q < xh)
                xh = q;
        }
        if (empty || !(xl <= xh))
            continue;
        double fx0 = floor((xl - geom->origin_x_m) / cell - 0.5);
        double fx1 = ceil((xh - geom->origin_x_m) / cell - 0.5);
        if (fx0 < 0.0)
            fx0 = 0.0;
        if (fx1 > (double)geom->width_cells - 1)
            fx1 = (double)geom->width_cells - 1;
        if (!(fx0 <= fx1))
            continue; /* row's band part outside the grid */
        if (skip && skip(ctx, (int32_t)fx0, (int32_t)fx1, iy))
            continue; /* no cell of the row's part needs a visit */
        size_t j = 0; /* segment index, found by binary search then walked */
        int j_valid = 0;
        for (int32_t ix = (int32_t)fx0; (double)ix <= fx1; ix++) {
            const double xc = geom->origin_x_m + ((double)ix + 0.5) * cell;
            const double ac = ux * (xc - x0) + uy * (yc - y0);
            if (ac < a0 || !(ac < a1))
                continue;
            if (skip && skip(ctx, ix, ix, iy))
                continue;
            if (!j_valid) {
                size_t lo_i = 0, hi_i = m - 1; /* a[lo_i] <= ac < a[hi_i] */
                while (hi_i - lo_i > 1) {
                    size_t mid = lo_i + (hi_i - lo_i) / 2;
                    if (a[mid] <= ac)
                        lo_i = mid;
                    else
                        hi_i = mid;
                }
                j = lo_i;
                j_valid = 1;
            } else {
                while (j + 2 < m && a[j + 1] <= ac)
                    j++;
                while (j > 0 && a[j] > ac)
                    j--;
            }
            const cov_pose_sample_t *p = &s[keep[j]], *q = &s[keep[j + 1]];
            if (j != seg_j) { /* the segment's heading change and 1 / length, once each */
                seg_j = j;
                seg_dpsi = wrap_pi(q->heading_rad - p->heading_rad);
                seg_inv = 1.0 / (a[j + 1] - a[j]);
            }
            const double t = (ac - a[j]) * seg_inv;
            const double px = p->x_m + t * (q->x_m - p->x_m);
            const double py = p->y_m + t * (q->y_m - p->y_m);
            const double psi = p->heading_rad + t * seg_dpsi;
            const double sxx = p->cov_xx_m2 + t * (q->cov_xx_m2 - p->cov_xx_m2);
            const double sxy = p->cov_xy_m2 + t * (q->cov_xy_m2 - p->cov_xy_m2);
            const double syy = p->cov_yy_m2 + t * (q->cov_yy_m2 - p->cov_yy_m2);
            if (!(psi == last_psi)) { /* same heading -> same normal: reuse it */
                last_psi = psi;
                cov_frames_starboard(psi, &nx, &ny);
            }
            const double mu = nx * (xc - px) + ny * (yc - py);
            double var = nx * nx * sxx + 2.0 * nx * ny * sxy + ny * ny * syy;
            const double sigma = var > 0.0 ? sqrt(var) : 0.0;
            if (fabs(mu) > reach_m + COV_LOOK_TAIL_SIGMAS * sigma)
                continue;
            if (fn(ctx, ix, iy, mu, sigma) != 0) {
                st = COV_ENOMEM;
                goto done;
            }
        }
    }
done:
    free(keep);
    free(a);
    return st;
}

typedef struct {
    cov_grid_t *g;
    const cov_lookmodel_t *lm;
    size_t looked;
    int row_r;           /* the look-table row of the last look, -1 none */
    const lt_row_t *row; /*   and that row (consecutive cells share it) */
} apply_ctx_t;

static int reserve_visit(void *vctx, int32_t ix, int32_t iy, double mu, double sigma) {
    (void)mu;
    (void)sigma;
    apply_ctx_t *c = vctx;
    return cov_grid_tile_reserve(c->g, ix / COV_TILE_SIDE, iy / COV_TILE_SIDE) != COV_OK;
}

/* Cells whose tiles are all allocated need no reservation: skip them (a whole
 * row's part at once) before any pose is computed. The set of tiles reserved
 * is unchanged. */
static int reserve_skip(void *vctx, int32_t ix0, int32_t ix1, int32_t iy) {
    apply_ctx_t *c = vctx;
    for (int32_t tx = ix0 / COV_TILE_SIDE; tx <= ix1 / COV_TILE_SIDE; tx++)
        if (!cov_grid_tile_allocated(c->g, tx, iy / COV_TILE_SIDE))
            return 0;
    return 1;
}

static int apply_visit(void *vctx, int32_t ix, int32_t iy, double mu, double sigma) {
    apply_ctx_t *c = vctx;
    /* The conservative table's bound of the (mu, sigma) bin (look.h), or the
     * fast-CDF look where the table has no row. sigma * 16 is exact. */
    cov_q16_t buf[COV_K_MAX];
    const cov_q16_t *look = NULL;
    const double sr = sigma * (double)COV_LOOK_TABLE_SIGMA_BINS_PER_M;
    if (c->lm->tabled && sr >= (double)LT_ROW0 && sr < (double)(LT_ROW0 + LT_ROWS)) {
        const int r = (int)sr - LT_ROW0;
        if (r != c->row_r) {
            c->row = cov_look_table_row(c->lm, r);
            c->row_r = c->row ? r : -1;
        }
        if (c->row)
            look = lt_row_entry(c->lm, c->row, mu);
    }
    if (!look) {
        if (cov_look_miss_q16(c->lm, mu, sigma, buf) != COV_OK)
            return 0; /* cannot happen: finite */
        look = buf;
    }
    /* Both are non-decreasing in k: level 0 at ONE means every level is, a
     * look that can tell nothing, which leaves the cell as it is. */
    if (look[0] == COV_Q16_ONE)
        return 0;
    const int K = c->lm->levels.k;
    cov_q16_t *cellp = cov_grid_cell_mut(c->g, ix, iy); /* tile already reserved */
    if (!cellp)
        return 1;
    cov_hist_fuse(K, cellp, look);
    c->looked++;
    return 0;
}

cov_status_t cov_pass_apply_range(cov_grid_t *g, const cov_lookmodel_t *lm,
                                  const cov_pose_sample_t *s, size_t n, const cov_pass_axis_t *axis,
                                  double a_from_m, double a_to_m, cov_pass_stats_t *stats) {
    if (!g || !lm || !axis)
        return COV_EINVAL;
    const cov_grid_config_t *geom = cov_grid_config(g);
    if (!cov_levels_equal(&geom->levels, cov_lookmodel_levels(lm)))
        return COV_EINVAL;
    if (cov_pass_validate(s, n, NULL) != COV_OK)
        return COV_EINVAL;
    const double reach = cov_curve_reach_m(cov_lookmodel_curve(lm));
    apply_ctx_t c = {g, lm, 0, -1, NULL};
    uint64_t gen0 = cov_grid_generation(g);
    cov_status_t st =
        traverse(geom, reach, s, n, axis, a_from_m, a_to_m, reserve_visit, reserve_skip, &c);
    if (st != COV_OK)
        return st;
    st = traverse(geom, reach, s, n, axis, a_from_m, a_to_m, apply_visit, NULL, &c);
    if (stats) {
        stats->cells_looked = c.looked;
        stats->tiles_touched = 0;
        size_t cur = 0;
        int32_t tx, ty;
        while (cov_grid_next_tile(g, &cur, &tx, &ty))
            if (cov_grid_tile_generation(g, tx, ty) > gen0)
                stats->tiles_touched++;
    }
    return st;
}

cov_status_t cov_pass_apply(cov_grid_t *g, const cov_lookmodel_t *lm, const cov_pose_sample_t *s,
                            size_t n, cov_pass_stats_t *stats) {
    if (!g || !lm)
        return COV_EINVAL;
    if (cov_pass_validate(s, n, NULL) != COV_OK)
        return COV_EINVAL;
    if (n < 2) {
        if (!cov_levels_equal(&cov_grid_config(g)->levels, cov_lookmodel_levels(lm)))
            return COV_EINVAL;
        if (stats)
            stats->cells_looked = stats->tiles_touched = 0;
        return COV_OK;
    }
    cov_pass_axis_t axis;
    if (cov_pass_axis_from_samples(s, n, &axis) != COV_OK)
        return COV_EINVAL;
    return cov_pass_apply_range(g, lm, s, n, &axis, -INFINITY, INFINITY, stats);
}
