/*
 * pass.c — one look per cell per pass (see pass.h for the geometry).
 */
#include "libcov/pass.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hist_inline.h"
#include "libcov/frames.h"
#include "look_internal.h"
#include "pass_look.h"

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
 * made are the same subset, in the same order, with the same poses. */
typedef int (*skip_fn)(void *ctx, int32_t ix0, int32_t ix1, int32_t iy);

/* traverse()'s visitor: one call per cell of the band with a(c) in range, with
 * its pose (pass_look.h) and segment. The visitor makes the reach cut
 * |mu| <= reach + 6 sigma. Non-zero stops the traversal (COV_ENOMEM). */
typedef int (*cell_fn)(void *ctx, int32_t ix, int32_t iy, const cell_pose_t *c, const seg_t *sg);

/* Inlined into each caller, so that the pass kernel's visitor (a constant
 * function pointer there) is inlined into the cell loop: pure speed. */
static inline __attribute__((always_inline)) cov_status_t
traverse(const cov_grid_config_t *geom, double reach_m, const cov_pose_sample_t *s, size_t n,
         const cov_pass_axis_t *axis, double a_from_m, double a_to_m, cell_fn fn, skip_fn skip,
         void *ctx);

/* The public visitor behind cov_pass_traverse_range: the exact look. */
typedef struct {
    cov_pass_visit_fn fn;
    void *ctx;
    double reach_m;
    normal_cache_t nc;
} exact_ctx_t;

static int exact_visit(void *vctx, int32_t ix, int32_t iy, const cell_pose_t *c, const seg_t *sg) {
    exact_ctx_t *x = vctx;
    double mu, sigma;
    exact_mu_sigma(&x->nc, sg, c, &mu, &sigma);
    if (fabs(mu) > x->reach_m + COV_LOOK_TAIL_SIGMAS * sigma)
        return 0;
    return x->fn(x->ctx, ix, iy, mu, sigma);
}

cov_status_t cov_pass_traverse_range(const cov_grid_config_t *geom, double reach_m,
                                     const cov_pose_sample_t *s, size_t n,
                                     const cov_pass_axis_t *axis, double a_from_m, double a_to_m,
                                     cov_pass_visit_fn fn, void *ctx) {
    if (!fn)
        return COV_EINVAL;
    exact_ctx_t x = {fn, ctx, reach_m, {NAN, 0.0, 0.0}};
    return traverse(geom, reach_m, s, n, axis, a_from_m, a_to_m, exact_visit, NULL, &x);
}

/* x-interval of row yc inside the band: intersect the two slabs
 * a0 <= ux (x-x0) + uy (yc-y0) <= a1 and e0 <= ex (x-x0) + ey (yc-y0) <= e1.
 * 0 if the row misses the band. */
static int row_span(const cov_pass_axis_t *axis, double yc, double a0, double a1, double e0,
                    double e1, double *xl_out, double *xh_out) {
    const double ux = axis->ux, uy = axis->uy, ex = uy, ey = -ux;
    const double x0 = axis->x0_m, y0 = axis->y0_m;
    double xl = -INFINITY, xh = INFINITY;
    const double coef[2] = {ux, ex}, off[2] = {uy * (yc - y0), ey * (yc - y0)};
    const double lo[2] = {a0, e0}, hi[2] = {a1, e1};
    for (int k = 0; k < 2; k++) {
        if (fabs(coef[k]) < 1e-12) {
            if (off[k] < lo[k] || off[k] > hi[k])
                return 0;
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
    *xl_out = xl;
    *xh_out = xh;
    return xl <= xh;
}

/* A local band: the e-range [e0, e1] outside which no cell whose pose lies on
 * the band's segments can pass the reach cut (band_build). */
typedef struct {
    double e0, e1;
} band_t;
#define BAND_CHUNK 8 /* segments per local band */

/* The samples kept (advancing along the leg) and the band's extent. */
typedef struct {
    size_t *keep;
    double *a;
    size_t m;
    double emin, emax, smax2, cos_min;
    band_t *band; /* local bands, one per BAND_CHUNK segments (band_build) */
    seg_t *seg;   /* per segment its constants, set on first use (seg.j == (size_t)-1 before) */
} kept_t;

static cov_status_t keep_samples(const cov_pose_sample_t *s, size_t n, const cov_pass_axis_t *axis,
                                 kept_t *k) {
    const double ex = axis->uy, ey = -axis->ux;
    k->keep = malloc(n * sizeof *k->keep);
    k->a = malloc(n * sizeof *k->a);
    if (!k->keep || !k->a)
        return COV_ENOMEM;
    k->m = 0;
    k->emin = INFINITY, k->emax = -INFINITY, k->smax2 = 0.0, k->cos_min = 1.0;
    for (size_t i = 0; i < n; i++) {
        double ai = cov_pass_along_m(axis, s[i].x_m, s[i].y_m);
        if (k->m > 0 && !(ai > k->a[k->m - 1]))
            continue;
        k->keep[k->m] = i;
        k->a[k->m] = ai;
        k->m++;
        double ei = ex * (s[i].x_m - axis->x0_m) + ey * (s[i].y_m - axis->y0_m);
        if (ei < k->emin)
            k->emin = ei;
        if (ei > k->emax)
            k->emax = ei;
        double l = max_eig(s[i].cov_xx_m2, s[i].cov_xy_m2, s[i].cov_yy_m2);
        if (l > k->smax2)
            k->smax2 = l;
        /* cos of the angle between the sample's heading and the axis */
        double c = fabs(sin(s[i].heading_rad) * axis->ux + cos(s[i].heading_rad) * axis->uy);
        if (c < k->cos_min)
            k->cos_min = c;
    }
    return COV_OK;
}

/* Segment j of the kept samples: the index a[j] <= ac < a[j+1], by binary
 * search for the row's first cell, then walked (the same j either way). */
static inline size_t find_segment(const double *a, size_t m, double ac, size_t j, int valid) {
    if (!valid) {
        size_t lo_i = 0, hi_i = m - 1; /* a[lo_i] <= ac < a[hi_i] */
        while (hi_i - lo_i > 1) {
            size_t mid = lo_i + (hi_i - lo_i) / 2;
            if (a[mid] <= ac)
                lo_i = mid;
            else
                hi_i = mid;
        }
        return lo_i;
    }
    while (j + 2 < m && a[j + 1] <= ac)
        j++;
    while (j > 0 && a[j] > ac)
        j--;
    return j;
}

static inline void seg_set(seg_t *sg, size_t j, const double *a, const cov_pose_sample_t *p,
                           const cov_pose_sample_t *q) {
    sg->j = j;
    sg->dpsi = wrap_pi(q->heading_rad - p->heading_rad);
    sg->inv = 1.0 / (a[j + 1] - a[j]);
    seg_fast_init(sg, p->heading_rad, p->cov_xx_m2, p->cov_xy_m2, p->cov_yy_m2, q->cov_xx_m2,
                  q->cov_xy_m2, q->cov_yy_m2);
}

/* min |cos(psi - alpha)| over the heading arc [psi0, psi0 + dpsi] that the
 * traversal interpolates, alpha the axis' compass heading; 0 when the arc
 * comes within 1e-9 rad of perpendicular to the axis. */
static double arc_cos_min(double psi0, double dpsi, double alpha) {
    double lo = psi0 - alpha, hi = lo + dpsi;
    if (lo > hi) {
        const double t = lo;
        lo = hi;
        hi = t;
    }
    const double kk = ceil((lo - 1e-9 - 0.5 * PI) / PI); /* first odd multiple of pi/2 >= lo */
    if (0.5 * PI + kk * PI <= hi + 1e-9)
        return 0.0;
    return fmin(fabs(cos(lo)), fabs(cos(hi)));
}

/* Local bands. The global band (traverse) holds every cell that can pass the
 * reach cut |mu| <= reach + 6 sigma, by the e-range of all samples, their
 * largest sigma and the smallest cos of the sample headings to the axis. A
 * cell's pose p lies on one segment (j, j+1): e(p) is between e_j and e_j+1,
 * sigma_p^2 <= the larger largest eigenvalue of the two covariances (the
 * largest eigenvalue is convex), and cos theta_p >= the arc's minimum above.
 * So with those of the chunk's segments, |e(c) - e(p)| = |mu| / cos theta_p
 * gives a band with the same 1 m of slack that holds every cell of these
 * segments passing the cut: a cell outside is never visited, exactly as
 * before (a pure speed-up). A chunk whose arcs come below cos 0.25 (the
 * global band's cap, beyond which cells may be left out) keeps the global
 * band; every band is clipped to it. */
static cov_status_t band_build(kept_t *k, const cov_pose_sample_t *s, const cov_pass_axis_t *axis,
                               double reach_m, double e0, double e1) {
    const size_t nseg = k->m - 1, nb = (nseg + BAND_CHUNK - 1) / BAND_CHUNK;
    k->band = malloc(nb * sizeof *k->band);
    if (!k->band)
        return COV_ENOMEM;
    const double alpha = atan2(axis->ux, axis->uy);
    for (size_t b = 0; b < nb; b++) {
        const size_t j0 = b * BAND_CHUNK, j1 = j0 + BAND_CHUNK < nseg ? j0 + BAND_CHUNK : nseg;
        double emin = INFINITY, emax = -INFINITY, smax2 = 0.0, cosm = 1.0;
        for (size_t j = j0; j <= j1; j++) { /* the samples of segments j0 .. j1 - 1 */
            const cov_pose_sample_t *p = &s[k->keep[j]];
            const double e = axis->uy * (p->x_m - axis->x0_m) - axis->ux * (p->y_m - axis->y0_m);
            emin = fmin(emin, e);
            emax = fmax(emax, e);
            smax2 = fmax(smax2, max_eig(p->cov_xx_m2, p->cov_xy_m2, p->cov_yy_m2));
            if (j < j1) {
                const cov_pose_sample_t *q = &s[k->keep[j + 1]];
                const double dpsi = wrap_pi(q->heading_rad - p->heading_rad);
                cosm = fmin(cosm, arc_cos_min(p->heading_rad, dpsi, alpha));
            }
        }
        cosm *= 1.0 - 1e-9;
        k->band[b].e0 = e0;
        k->band[b].e1 = e1;
        if (cosm >= 0.25) {
            const double ext = (reach_m + COV_LOOK_TAIL_SIGMAS * sqrt(smax2)) / cosm + 1.0;
            k->band[b].e0 = fmax(emin - ext, e0);
            k->band[b].e1 = fmin(emax + ext, e1);
        }
    }
    return COV_OK;
}

/* The row's cells fx0..fx1 narrowed to the union of its local bands: the
 * bands of the segments its cells' along-track range [a(fx0), a(fx1)] meets
 * (a(c) is monotone along a row). A cell left out is outside the band of its
 * own segment's chunk, so fails the reach cut (band_build; the 1 m of slack
 * covers the rounding of the slab ends): a pure speed-up. 0: no cell left. */
static int narrow_row(const kept_t *k, const cov_grid_config_t *geom, const cov_pass_axis_t *axis,
                      double yc, double a0, double a1, int32_t *fx0, int32_t *fx1) {
    const double cell = geom->cell_m;
    double alo = cov_pass_along_m(axis, geom->origin_x_m + ((double)*fx0 + 0.5) * cell, yc);
    double ahi = cov_pass_along_m(axis, geom->origin_x_m + ((double)*fx1 + 0.5) * cell, yc);
    if (alo > ahi) {
        const double t = alo;
        alo = ahi;
        ahi = t;
    }
    alo = fmax(alo, a0);
    ahi = fmin(ahi, a1);
    if (!(alo <= ahi))
        return 0;
    const size_t b0 = find_segment(k->a, k->m, alo, 0, 0) / BAND_CHUNK;
    const size_t b1 = find_segment(k->a, k->m, ahi, 0, 0) / BAND_CHUNK;
    if (b1 - b0 > 64)
        return 1; /* many bands: the per-cell check alone */
    double xl = INFINITY, xh = -INFINITY;
    for (size_t b = b0; b <= b1; b++) {
        const size_t j0 = b * BAND_CHUNK;
        const size_t j1 = j0 + BAND_CHUNK < k->m - 1 ? j0 + BAND_CHUNK : k->m - 1;
        double l, h;
        if (row_span(axis, yc, fmax(k->a[j0], a0), fmin(k->a[j1], a1), k->band[b].e0, k->band[b].e1,
                     &l, &h)) {
            xl = fmin(xl, l);
            xh = fmax(xh, h);
        }
    }
    if (!(xl <= xh))
        return 0;
    const double n0 = floor((xl - geom->origin_x_m) / cell - 0.5);
    const double n1 = ceil((xh - geom->origin_x_m) / cell - 0.5);
    if (n0 > (double)*fx0)
        *fx0 = n0 > (double)*fx1 ? *fx1 + 1 : (int32_t)n0;
    if (n1 < (double)*fx1)
        *fx1 = n1 < (double)*fx0 ? *fx0 - 1 : (int32_t)n1;
    return *fx0 <= *fx1;
}

/* One row's cells ix0..ix1 (iy, centre yc): the cells with a(c) in [a0, a1). */
static inline __attribute__((always_inline)) int
traverse_row(const cov_grid_config_t *geom, const cov_pose_sample_t *s, const kept_t *k,
             const cov_pass_axis_t *axis, double a0, double a1, int32_t ix0, int32_t ix1,
             int32_t iy, double yc, cell_fn fn, skip_fn skip, void *ctx) {
    const double ux = axis->ux, uy = axis->uy, x0 = axis->x0_m, y0 = axis->y0_m;
    size_t j = 0;
    int j_valid = 0;
    for (int32_t ix = ix0; ix <= ix1; ix++) {
        const double xc = geom->origin_x_m + ((double)ix + 0.5) * geom->cell_m;
        const double ac = ux * (xc - x0) + uy * (yc - y0);
        if (ac < a0 || !(ac < a1))
            continue;
        if (skip && skip(ctx, ix, ix, iy))
            continue;
        j = find_segment(k->a, k->m, ac, j, j_valid);
        j_valid = 1;
        const band_t *b = &k->band[j / BAND_CHUNK];
        const double ec = uy * (xc - x0) - ux * (yc - y0);
        if (ec < b->e0 || ec > b->e1)
            continue; /* outside the local band: fails the reach cut */
        const cov_pose_sample_t *p = &s[k->keep[j]], *q = &s[k->keep[j + 1]];
        seg_t *sg = &k->seg[j];
        if (sg->j != j) /* the segment's constants, once each: a row may cross many segments */
            seg_set(sg, j, k->a, p, q);
        const double t = (ac - k->a[j]) * sg->inv;
        const double px = p->x_m + t * (q->x_m - p->x_m);
        const double py = p->y_m + t * (q->y_m - p->y_m);
        cell_pose_t c;
        c.d_rad = t * sg->dpsi;
        c.psi_rad = p->heading_rad + c.d_rad;
        c.sxx_m2 = p->cov_xx_m2 + t * (q->cov_xx_m2 - p->cov_xx_m2);
        c.sxy_m2 = p->cov_xy_m2 + t * (q->cov_xy_m2 - p->cov_xy_m2);
        c.syy_m2 = p->cov_yy_m2 + t * (q->cov_yy_m2 - p->cov_yy_m2);
        c.a_m = xc - px;
        c.b_m = yc - py;
        if (fn(ctx, ix, iy, &c, sg) != 0)
            return 1;
    }
    return 0;
}

static int traverse_args_ok(const cov_grid_config_t *geom, double reach_m,
                            const cov_pass_axis_t *axis, double a_from_m, double a_to_m) {
    return axis && isfinite(reach_m) && reach_m >= 0.0 && geom->cell_m > 0.0 && !isnan(a_from_m) &&
           !isnan(a_to_m) && isfinite(axis->x0_m) && isfinite(axis->y0_m) && isfinite(axis->ux) &&
           isfinite(axis->uy) && !(fabs(hypot(axis->ux, axis->uy) - 1.0) > 1e-9);
}

/* The rows of the band's bounding box, clipped to the grid; 0 if none (then
 * fy0 may be too large for an int32_t, so it is never cast). */
static int band_rows(const cov_grid_config_t *geom, const cov_pass_axis_t *axis, double a0,
                     double a1, double e0, double e1, double *fy0, double *fy1) {
    const double ca[4] = {a0, a1, a1, a0}, ce[4] = {e0, e0, e1, e1};
    double ymin = INFINITY, ymax = -INFINITY;
    for (int i = 0; i < 4; i++) {
        const double cy = axis->y0_m + ca[i] * axis->uy + ce[i] * -axis->ux;
        if (cy < ymin)
            ymin = cy;
        if (cy > ymax)
            ymax = cy;
    }
    *fy0 = floor((ymin - geom->origin_y_m) / geom->cell_m - 0.5);
    *fy1 = ceil((ymax - geom->origin_y_m) / geom->cell_m - 0.5);
    if (*fy0 < 0.0)
        *fy0 = 0.0;
    if (*fy1 > (double)geom->height_cells - 1)
        *fy1 = (double)geom->height_cells - 1;
    return *fy0 <= *fy1;
}

/* The cells of row yc inside the band, clipped to the grid; 0 if none. */
static int band_cols(const cov_grid_config_t *geom, const cov_pass_axis_t *axis, double yc,
                     double a0, double a1, double e0, double e1, int32_t *ix0, int32_t *ix1) {
    double xl, xh;
    if (!row_span(axis, yc, a0, a1, e0, e1, &xl, &xh))
        return 0;
    double fx0 = floor((xl - geom->origin_x_m) / geom->cell_m - 0.5);
    double fx1 = ceil((xh - geom->origin_x_m) / geom->cell_m - 0.5);
    if (fx0 < 0.0)
        fx0 = 0.0;
    if (fx1 > (double)geom->width_cells - 1)
        fx1 = (double)geom->width_cells - 1;
    if (!(fx0 <= fx1))
        return 0;
    *ix0 = (int32_t)fx0;
    *ix1 = (int32_t)fx1;
    return 1;
}

static inline cov_status_t traverse(const cov_grid_config_t *geom, double reach_m,
                                    const cov_pose_sample_t *s, size_t n,
                                    const cov_pass_axis_t *axis, double a_from_m, double a_to_m,
                                    cell_fn fn, skip_fn skip, void *ctx) {
    if (!geom || !fn || !traverse_args_ok(geom, reach_m, axis, a_from_m, a_to_m) ||
        cov_pass_validate(s, n, NULL) != COV_OK)
        return COV_EINVAL;
    if (n < 2)
        return COV_OK;
    kept_t k = {0};
    cov_status_t st = keep_samples(s, n, axis, &k);
    if (st != COV_OK || k.m < 2)
        goto done;

    /* Band in leg coordinates: a in [a0, a1), e in [e0, e1]. A looked cell c
     * and its interpolated pose p share the same a, so c - p is normal to the
     * axis and |e(c) - e(p)| = |mu| / cos(theta), theta the heading's angle to
     * the axis: the band is widened by that factor (capped at 4, i.e. 75 deg;
     * beyond it cells may be left out, which errs toward less coverage). */
    const double cos_min = k.cos_min < 0.25 ? 0.25 : k.cos_min;
    const double ext = (reach_m + COV_LOOK_TAIL_SIGMAS * sqrt(k.smax2)) / cos_min + 1.0;
    const double a0 = k.a[0] > a_from_m ? k.a[0] : a_from_m;
    const double a1 = k.a[k.m - 1] < a_to_m ? k.a[k.m - 1] : a_to_m;
    if (!(a0 < a1))
        goto done;
    const double e0 = k.emin - ext, e1 = k.emax + ext;
    st = band_build(&k, s, axis, reach_m, e0, e1);
    if (st != COV_OK)
        goto done;
    k.seg = malloc((k.m - 1) * sizeof *k.seg);
    if (!k.seg) {
        st = COV_ENOMEM;
        goto done;
    }
    for (size_t j = 0; j + 1 < k.m; j++)
        k.seg[j].j = (size_t)-1;

    double fy0, fy1;
    if (!band_rows(geom, axis, a0, a1, e0, e1, &fy0, &fy1))
        goto done;

    /* The segment's constants are a function of the segment alone, so results
     * do not depend on the order or the range of the traversal
     * (cov_pass_apply_range stays bit-exact). */
    for (int32_t iy = (int32_t)fy0; (double)iy <= fy1; iy++) {
        const double yc = geom->origin_y_m + ((double)iy + 0.5) * geom->cell_m;
        int32_t ix0, ix1;
        if (!band_cols(geom, axis, yc, a0, a1, e0, e1, &ix0, &ix1))
            continue; /* the row misses the band or the grid */
        if (!narrow_row(&k, geom, axis, yc, a0, a1, &ix0, &ix1))
            continue; /* the row meets no local band */
        if (skip && skip(ctx, ix0, ix1, iy))
            continue; /* no cell of the row's part needs a visit */
        if (traverse_row(geom, s, &k, axis, a0, a1, ix0, ix1, iy, yc, fn, skip, ctx)) {
            st = COV_ENOMEM;
            goto done;
        }
    }
done:
    free(k.keep);
    free(k.a);
    free(k.band);
    free(k.seg);
    return st;
}
/* The pass kernel's state. Tiles: a run of looked cells in one tile takes one
 * cov_grid_tile_mut at its first cell and one at its end, with the generation
 * advanced as by one call per looked cell (tile_run_end): the same stamps. */
typedef struct {
    cov_grid_t *g;
    const cov_lookmodel_t *lm;
    double reach_m;
    size_t looked;
    normal_cache_t nc;
    sigma_bin_t sb;
    int32_t tx, ty;   /* the tile of the open run (tx = -1: none) */
    cov_q16_t *tile;  /*   its values */
    size_t run;       /*   its looked cells */
    int32_t atx, aty; /* the reservation pass: the last tile found allocated */
} apply_ctx_t;

/* Close the open tile run: n looked cells in one tile have advanced the
 * generation by n and stamped the tile with the last of them, as n calls of
 * cov_grid_cell_mut did. The second cov_grid_tile_mut cannot fail: the tile
 * is the grid's own and allocated since the first. */
static void tile_run_end(apply_ctx_t *c) {
    if (c->tx >= 0 && c->run > 1) {
        cov_grid_set_generation(c->g, cov_grid_generation(c->g) + (uint64_t)(c->run - 2));
        (void)cov_grid_tile_mut(c->g, c->tx, c->ty);
    }
    c->tx = -1;
    c->run = 0;
}

/* The traversal is row-major: this tile's part of the next row is written
 * about one grid row from now. Fetch it into the cache (pure speed). */
static inline void prefetch_next_row(const cov_q16_t *tile, int32_t iy, int K) {
    const int32_t r = iy % COV_TILE_SIDE + 1;
    if (r >= COV_TILE_SIDE)
        return;
    const char *p = (const char *)(tile + (size_t)r * COV_TILE_SIDE * (size_t)K);
    for (size_t b = 0; b < (size_t)COV_TILE_SIDE * (size_t)K * sizeof *tile; b += 64)
        __builtin_prefetch(p + b, 1, 3);
}

/* The cell's values for a write, through the tile run. NULL: out of memory. */
static inline cov_q16_t *cell_for_write(apply_ctx_t *c, int32_t ix, int32_t iy) {
    const int32_t tx = ix / COV_TILE_SIDE, ty = iy / COV_TILE_SIDE;
    if (tx != c->tx || ty != c->ty) {
        tile_run_end(c);
        c->tile = cov_grid_tile_mut(c->g, tx, ty); /* tile already reserved */
        if (!c->tile)
            return NULL;
        c->tx = tx;
        c->ty = ty;
        prefetch_next_row(c->tile, iy, c->lm->levels.k);
    }
    c->run++;
    const int K = c->lm->levels.k;
    return c->tile + ((size_t)(iy % COV_TILE_SIDE) * COV_TILE_SIDE + (size_t)(ix % COV_TILE_SIDE)) *
                         (size_t)K;
}

static int reserve_visit(void *vctx, int32_t ix, int32_t iy, const cell_pose_t *p,
                         const seg_t *sg) {
    apply_ctx_t *c = vctx;
    int visit = fast_reach(c->reach_m, sg, p);
    if (visit < 0) { /* the exact traversal's own decision */
        double mu, sigma;
        exact_mu_sigma(&c->nc, sg, p, &mu, &sigma);
        visit = !(fabs(mu) > c->reach_m + COV_LOOK_TAIL_SIGMAS * sigma);
    }
    if (!visit)
        return 0;
    return cov_grid_tile_reserve(c->g, ix / COV_TILE_SIDE, iy / COV_TILE_SIDE) != COV_OK;
}

/* Cells whose tiles are all allocated need no reservation: skip them (a whole
 * row's part at once) before any pose is computed. The set of tiles reserved
 * is unchanged. */
static int reserve_skip(void *vctx, int32_t ix0, int32_t ix1, int32_t iy) {
    apply_ctx_t *c = vctx;
    const int32_t ty = iy / COV_TILE_SIDE;
    for (int32_t tx = ix0 / COV_TILE_SIDE; tx <= ix1 / COV_TILE_SIDE; tx++) {
        if (tx == c->atx && ty == c->aty)
            continue; /* allocated tiles stay allocated during the pass */
        if (!cov_grid_tile_allocated(c->g, tx, ty))
            return 0;
        c->atx = tx;
        c->aty = ty;
    }
    return 1;
}

/* The exact look's entry (the kernel before pass_look.h): the table's bound of
 * the (mu, sigma) bin (look.h), or the fast-CDF look in buf where the table
 * has no row. NULL: the traversal skips the cell (the reach cut). */
static const cov_q16_t *exact_entry(apply_ctx_t *c, const seg_t *sg, const cell_pose_t *p,
                                    cov_q16_t *buf) {
    double mu, sigma;
    exact_mu_sigma(&c->nc, sg, p, &mu, &sigma);
    if (fabs(mu) > c->reach_m + COV_LOOK_TAIL_SIGMAS * sigma)
        return NULL;
    const cov_q16_t *e = cov_look_table_entry(c->lm, mu, sigma); /* sigma * 16 is exact */
    if (e)
        return e;
    if (cov_look_miss_q16(c->lm, mu, sigma, buf) != COV_OK)
        return NULL; /* cannot happen: finite */
    return buf;
}

static int apply_visit(void *vctx, int32_t ix, int32_t iy, const cell_pose_t *p, const seg_t *sg) {
    apply_ctx_t *c = vctx;
    cov_q16_t buf[COV_K_MAX];
    const cov_q16_t *look = fast_entry(&c->sb, c->lm, c->reach_m, sg, p);
    if (!look)
        look = exact_entry(c, sg, p, buf);
    /* Both are non-decreasing in k: level 0 at ONE means every level is, a
     * look that can tell nothing, which leaves the cell as it is. */
    if (!look || look[0] == COV_Q16_ONE)
        return 0;
    cov_q16_t *cellp = cell_for_write(c, ix, iy);
    if (!cellp)
        return 1;
    hist_fuse(c->lm->levels.k, cellp, look);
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
    apply_ctx_t c = {.g = g,
                     .lm = lm,
                     .reach_m = reach,
                     .nc = {NAN, 0.0, 0.0},
                     .sb = {.k = -1},
                     .tx = -1,
                     .atx = -1};
    uint64_t gen0 = cov_grid_generation(g);
    cov_status_t st =
        traverse(geom, reach, s, n, axis, a_from_m, a_to_m, reserve_visit, reserve_skip, &c);
    if (st != COV_OK)
        return st;
    st = traverse(geom, reach, s, n, axis, a_from_m, a_to_m, apply_visit, NULL, &c);
    tile_run_end(&c);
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
