/*
 * criteria_parts.c — one tile's parts of (16), (17) and the confident mean
 * (criteria.h): one read of each region cell, its K values converted once per
 * use through hist_inline.h (the exported functions' arithmetic, inlined).
 * Every evaluation, full or incremental, sums cells through this one loop, so
 * they give the same doubles.
 */
#include <stdint.h>

#include "hist_inline.h"
#include "libcov/criteria.h"

/* LES_alpha from below (criteria.h); cov_hist_lower_shortfall is this. */
static inline double lower_shortfall(const cov_levels_t *lv, const cov_q16_t *cell, double alpha) {
    if (!cell || !(alpha > 0.0))
        return 0.5;
    if (alpha > 1.0)
        alpha = 1.0;
    /* quantile function from below: q_u >= w_k on (M_k, M_{k+1}]; on (0, M_1] it is >= 0.5 */
    double integral = 0.0, prev_m = 0.0, prev_w = 0.5;
    for (int k = 0; k <= lv->k; k++) {
        double m = k < lv->k ? hist_q16_to_miss(cell[k]) : 1.0;
        if (m > 1.0)
            m = 1.0;
        double hi = m < alpha ? m : alpha;
        if (hi > prev_m)
            integral += (hi - prev_m) * prev_w;
        if (m >= alpha)
            break;
        if (m > prev_m)
            prev_m = m;
        if (k < lv->k)
            prev_w = lv->w[k];
    }
    return integral / alpha;
}

double cov_hist_lower_shortfall(const cov_levels_t *lv, const cov_q16_t *cell, double alpha) {
    return lower_shortfall(lv, cell, alpha);
}

/* What one pass over a tile's region cells adds up. */
typedef struct {
    const cov_levels_t *lv;
    int crit, les; /* which parts are wanted */
    int j16;       /* (16): the level at or above w_thresh (-1: none) */
    double p2;
    double alpha; /* the shortfall's */
    cov_criteria_part_t c;
    cov_shortfall_part_t s;
} acc_t;

/* 1 if every level of the cell is COV_Q16_ONE (never seen): its mean is 0.5
 * exactly (hist_inline.h) and M_1 = 1, so it adds nothing to either part. No
 * floating point: cheaper than finding that out through the mean. */
static inline int never_seen(const cov_q16_t *c, int k) {
    unsigned miss = 0;
    for (int i = 0; i < k; i++)
        miss |= (unsigned)(cov_q16_t)~c[i];
    return miss == 0;
}

static inline void add_cell(acc_t *a, const cov_q16_t *c) {
    if (never_seen(c, a->lv->k))
        return;
    if (a->crit) {
        const double gain = hist_mean(a->lv, c) - 0.5;
        if (gain > 0.0) { /* else nothing seen */
            a->c.seen++;
            a->c.sum_gain += gain;
            /* P(W >= w_thresh) >= p2 <=> 1 - M_j >= p2 */
            if (a->j16 >= 0 && 1.0 - hist_q16_to_miss(c[a->j16]) >= a->p2)
                a->c.n16++;
        }
    }
    if (a->les && c[0] != COV_Q16_ONE) { /* M_1 = 1: the lowest alpha are all 0.5 */
        a->s.sum_gain += lower_shortfall(a->lv, c, a->alpha) - 0.5;
        a->s.terms++;
    }
}

/* Every cell of tile (tx, ty) that lies in the region, row by row (a tile
 * that is not allocated reads as "nothing seen" and adds nothing). */
static void add_tile(const cov_grid_t *g, const cov_region_t *region, int32_t tx, int32_t ty,
                     acc_t *a) {
    const cov_grid_config_t *cfg = cov_grid_config(g);
    const int K = cfg->levels.k;
    const cov_q16_t *t = cov_grid_tile_once(g, tx, ty); /* tile by tile: no cache churn */
    if (!t)
        return;
    const uint64_t *mask = NULL;
    cov_tile_class_t cls = cov_region_tile(region, tx, ty, &mask);
    if (cls == COV_TILE_OUT)
        return;
    for (int cy = 0; cy < COV_TILE_SIDE; cy++) {
        int32_t iy = ty * COV_TILE_SIDE + cy;
        if (iy >= cfg->height_cells)
            break;
        for (int cx = 0; cx < COV_TILE_SIDE; cx++) {
            int32_t ix = tx * COV_TILE_SIDE + cx;
            if (ix >= cfg->width_cells)
                break;
            unsigned bit = (unsigned)(cy * COV_TILE_SIDE + cx);
            if (cls == COV_TILE_PARTIAL && !(mask[bit / 64] >> (bit % 64) & 1u))
                continue;
            add_cell(a, t + (size_t)bit * (size_t)K);
        }
    }
}

cov_status_t cov_criteria_tile_parts(const cov_grid_t *g, const cov_region_t *region,
                                     const cov_objective_t *obj, double alpha, int32_t tx,
                                     int32_t ty, cov_criteria_part_t *crit,
                                     cov_shortfall_part_t *les) {
    if (!g || !region || (!crit && !les))
        return COV_EINVAL;
    if (crit && cov_objective_check(obj) != COV_OK)
        return COV_EINVAL;
    if (les && (!(alpha > 0.0) || alpha > 1.0))
        return COV_EINVAL;
    if (tx < 0 || ty < 0 || tx >= cov_grid_tiles_x(g) || ty >= cov_grid_tiles_y(g))
        return COV_ERANGE;
    const cov_levels_t *lv = &cov_grid_config(g)->levels;
    acc_t a = {lv, crit != NULL, les != NULL, -1, 0.0, alpha, {0.0, 0, 0}, {0.0, 0}};
    if (crit) {
        a.j16 = cov_levels_index_at_or_above(lv, obj->w_thresh);
        a.p2 = obj->p2;
    }
    add_tile(g, region, tx, ty, &a);
    if (crit)
        *crit = a.c;
    if (les)
        *les = a.s;
    return COV_OK;
}

cov_status_t cov_criteria_tile_part(const cov_grid_t *g, const cov_region_t *region,
                                    const cov_objective_t *obj, int32_t tx, int32_t ty,
                                    cov_criteria_part_t *out) {
    if (!out)
        return COV_EINVAL;
    return cov_criteria_tile_parts(g, region, obj, 1.0, tx, ty, out, NULL);
}

cov_status_t cov_criteria_tile_shortfall(const cov_grid_t *g, const cov_region_t *region,
                                         double alpha, int32_t tx, int32_t ty,
                                         cov_shortfall_part_t *out) {
    if (!out)
        return COV_EINVAL;
    return cov_criteria_tile_parts(g, region, NULL, alpha, tx, ty, NULL, out);
}
