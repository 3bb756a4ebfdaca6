/*
 * criteria.c — (16) and (17) over a rasterised workspace.
 */
#include "libcov/criteria.h"

#include <float.h>
#include <math.h>

#include "libcov/hist.h"

/* 0.5 + sum / N, rounded toward less coverage: never above the exact mean of
 * the per-cell values whose double-precision sum is `sum`. With u = 2^-53:
 * `terms` non-negative per-cell gains were summed, each <= 1 and computed in
 * at most 3K + 5 roundings (cov_hist_mean, cov_hist_lower_shortfall: a
 * difference, a product and a sum per level, then a division and the - 0.5),
 * so off by at most (3K + 5) u each, within the 4 (K + 3) u per term below; their recursive sums
 * (per tile, then the tiles: at most 2 terms additions) add at most 2 terms u sum; the subtraction
 * and the division below at most 2 u sum. The deduction err = 2u (2 terms + 2) (sum + K + 3)
 * exceeds all of that (with a factor 2 for the second-order terms); one step
 * down after the addition covers its rounding. Nothing summed: exactly 0.5. */
static double mean_toward_less(double sum, size_t terms, int K, size_t N) {
    if (terms == 0 || !(sum > 0.0))
        return 0.5;
    const double err = DBL_EPSILON * (2.0 * (double)terms + 2.0) * (sum + (double)K + 3.0);
    const double g = sum - err;
    if (!(g > 0.0))
        return 0.5;
    return nextafter(0.5 + g / (double)N, 0.0);
}

cov_status_t cov_objective_check(const cov_objective_t *o) {
    if (!o)
        return COV_EINVAL;
    if (!isfinite(o->w_thresh) || !(o->w_thresh > 0.5) || o->w_thresh > 1.0)
        return COV_EINVAL;
    if (!isfinite(o->p2) || o->p2 < 0.0 || o->p2 > 1.0)
        return COV_EINVAL;
    if (!isfinite(o->p1) || o->p1 < 0.0 || o->p1 > 1.0)
        return COV_EINVAL;
    if (!isfinite(o->w_avg) || o->w_avg < 0.5 || o->w_avg > 1.0)
        return COV_EINVAL;
    return COV_OK;
}

cov_status_t cov_criteria_from_parts(const cov_criteria_part_t *parts, size_t n,
                                     const cov_region_t *region, const cov_objective_t *obj,
                                     cov_criteria_t *out) {
    if ((!parts && n) || !region || !out || cov_objective_check(obj) != COV_OK)
        return COV_EINVAL;
    const size_t N = cov_region_cells(region);
    if (N == 0)
        return COV_EINVAL;
    double sum_gain = 0.0;
    size_t n16 = 0, seen = 0;
    for (size_t i = 0; i < n; i++) {
        sum_gain += parts[i].sum_gain;
        n16 += parts[i].n16;
        seen += parts[i].seen;
    }
    cov_criteria_t r;
    r.cells = N;
    r.cells_seen = seen;
    r.mean = mean_toward_less(sum_gain, seen, COV_K_MAX, N);
    if (obj->p2 <= 0.0)
        n16 = N; /* every cell, seen or not, has P(W >= w) >= 0 */
    r.frac16 = (double)n16 / (double)N;
    r.met16 = r.frac16 > obj->p1;
    r.met17 = r.mean > obj->w_avg;
    *out = r;
    return COV_OK;
}

cov_status_t cov_criteria_eval(const cov_grid_t *g, const cov_region_t *region,
                               const cov_objective_t *obj, cov_criteria_t *out) {
    if (!g || !region || !out || cov_objective_check(obj) != COV_OK)
        return COV_EINVAL;
    if (cov_region_cells(region) == 0)
        return COV_EINVAL;
    /* per tile, then the tiles in slot order: the grouping cov_criteria_from_parts
     * uses, so an incremental evaluation gives the same doubles */
    cov_criteria_part_t total = {0.0, 0, 0};
    size_t cur = 0;
    int32_t tx, ty;
    while (cov_grid_next_tile(g, &cur, &tx, &ty)) {
        cov_criteria_part_t p;
        cov_criteria_tile_part(g, region, obj, tx, ty, &p);
        total.sum_gain += p.sum_gain;
        total.n16 += p.n16;
        total.seen += p.seen;
    }
    return cov_criteria_from_parts(&total, 1, region, obj, out);
}

cov_status_t cov_criteria_shortfall_from_parts(const cov_shortfall_part_t *parts, size_t n,
                                               const cov_region_t *region, int k,
                                               double *mean_bound) {
    if ((!parts && n) || !region || !mean_bound || k < 1 || k > COV_K_MAX)
        return COV_EINVAL;
    const size_t N = cov_region_cells(region);
    if (N == 0)
        return COV_EINVAL;
    double sum_gain = 0.0;
    size_t terms = 0;
    for (size_t i = 0; i < n; i++) {
        sum_gain += parts[i].sum_gain;
        terms += parts[i].terms;
    }
    /* per tile, then the tiles (as (17)); a shortfall takes at most 3K + 5 roundings,
     * within the per-cell share of the deduction, 4 (K + 3) u */
    *mean_bound = mean_toward_less(sum_gain, terms, k, N);
    return COV_OK;
}

cov_status_t cov_criteria_confident_mean(const cov_grid_t *g, const cov_region_t *region,
                                         double alpha, double *mean_bound) {
    if (!g || !region || !mean_bound || !(alpha > 0.0) || alpha > 1.0)
        return COV_EINVAL;
    if (cov_region_cells(region) == 0)
        return COV_EINVAL;
    /* per tile, then the tiles in slot order: the grouping of the parts */
    cov_shortfall_part_t total = {0.0, 0};
    size_t cur = 0;
    int32_t tx, ty;
    while (cov_grid_next_tile(g, &cur, &tx, &ty)) {
        cov_shortfall_part_t p;
        cov_criteria_tile_shortfall(g, region, alpha, tx, ty, &p);
        total.sum_gain += p.sum_gain;
        total.terms += p.terms;
    }
    return cov_criteria_shortfall_from_parts(&total, 1, region, cov_grid_levels_k(g), mean_bound);
}
