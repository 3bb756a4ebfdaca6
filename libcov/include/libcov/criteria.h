/*
 * criteria.h — mission completion criteria (16) and (17) over a region.
 *
 * (16)  (1/N) #{ i : P(W_i >= w_thresh) >= P2 }  >  P1
 * (17)  (1/N) sum_i E[W_i]                       >  w_avg
 *
 * N is the number of workspace cells (region). Every per-cell quantity is the
 * conservative fixed-point bound of hist.h (lower Riemann mean; P(W >= w) at
 * the smallest level >= w), so a criterion reported met is met by the exact
 * histogram too. Unallocated tiles count as "nothing seen" (E[W] = 0.5).
 */
#ifndef LIBCOV_CRITERIA_H
#define LIBCOV_CRITERIA_H

#include <stddef.h>

#include "libcov/grid.h"
#include "libcov/polygon.h"
#include "libcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cov_objective {
    double w_thresh; /* (16) coverage level, in (0.5, 1] */
    double p2;       /* (16) required P(W >= w_thresh) per cell, in [0, 1] */
    double p1;       /* (16) required fraction of cells, in [0, 1] */
    double w_avg;    /* (17) required mean coverage, in [0.5, 1] (paper: 0.985) */
} cov_objective_t;

typedef struct cov_criteria {
    size_t cells;      /* N: cells in the region */
    size_t cells_seen; /* region cells with any level below 1 */
    double mean;       /* (17) left side: lower bound of the mean of E[W], rounded down */
    double frac16;     /* (16) left side: fraction of cells meeting P2 */
    int met16;         /* 1 if (16) holds */
    int met17;         /* 1 if (17) holds */
} cov_criteria_t;

/* One tile's share of (16) and (17): for an incremental evaluation that
 * recomputes only the tiles that changed. */
typedef struct cov_criteria_part {
    double sum_gain; /* sum over the tile's region cells of E[W] - 0.5 (lower bound) */
    size_t n16;      /* its region cells meeting P2 */
    size_t seen;     /* its region cells with any level below 1 */
} cov_criteria_part_t;

/* The part of tile (tx, ty) (zero for an unallocated tile or one outside the
 * region). COV_OK, COV_EINVAL, COV_ERANGE. */
cov_status_t cov_criteria_tile_part(const cov_grid_t *g, const cov_region_t *region,
                                    const cov_objective_t *obj, int32_t tx, int32_t ty,
                                    cov_criteria_part_t *out);
/* The criteria from the parts of every tile, in slot order (ty * tiles_x + tx;
 * zero parts may be included or left out): bit for bit what
 * cov_criteria_eval gives for the grid. COV_OK, COV_EINVAL. */
cov_status_t cov_criteria_from_parts(const cov_criteria_part_t *parts, size_t n,
                                     const cov_region_t *region, const cov_objective_t *obj,
                                     cov_criteria_t *out);

/* Validate an objective. COV_OK or COV_EINVAL. */
cov_status_t cov_objective_check(const cov_objective_t *obj);

/* Evaluate (16) and (17). The region must have been built on this grid's
 * geometry. COV_OK, COV_EINVAL (NULL, bad objective, empty region). */
cov_status_t cov_criteria_eval(const cov_grid_t *g, const cov_region_t *region,
                               const cov_objective_t *obj, cov_criteria_t *out);

/*
 * A stopping rule with a stated confidence (an addition to the paper).
 *
 * (17) bounds the EXPECTED workspace mean; the actual mean X = (1/N) sum W_i
 * can still fall short of w_avg in a sizeable share of missions. For a
 * confidence 1 - alpha we want a number q with P(X >= q) >= 1 - alpha.
 * The cells' W_i are strongly dependent (one pose error shifts a whole swath)
 * and the map only holds their marginals, so the bound must hold for ANY
 * dependence. The lower expected shortfall
 *     LES_alpha(X) = (1/alpha) * integral_0^alpha q_u(X) du
 * (q_u the u-quantile) is super-additive: LES_alpha(sum W_i) >= sum LES_alpha(W_i)
 * for every joint law with these marginals, and q_alpha(X) >= LES_alpha(X).
 * Hence
 *     P( X >= (1/N) sum_i LES_alpha(W_i) ) >= 1 - alpha.
 * Each LES_alpha(W_i) is read from the cell's histogram from below: the
 * u-quantile is at least w_k for u in (M_k, M_{k+1}] (w_0 = 0.5, M_0 = 0,
 * M_{K+1} = 1), rounded toward less coverage like everything else.
 * The confident rule stops when that bound exceeds w_avg.
 */

/* Lower bound of LES_alpha(W) of one cell (cell NULL = nothing seen: 0.5).
 * alpha in (0, 1]; alpha = 1 gives the lower Riemann mean. */
double cov_hist_lower_shortfall(const cov_levels_t *levels, const cov_q16_t *cell, double alpha);

/* Lower bound q of the actual workspace mean that holds with probability
 * >= 1 - alpha: q = (1/N) sum over region cells of cov_hist_lower_shortfall,
 * summed per tile, then the tiles in slot order (as cov_criteria_eval), so that
 * an incremental evaluation gives the same double.
 * COV_OK, COV_EINVAL (NULL, alpha outside (0, 1], empty region). */
cov_status_t cov_criteria_confident_mean(const cov_grid_t *g, const cov_region_t *region,
                                         double alpha, double *mean_bound);

/* One tile's share of the confident mean. */
typedef struct cov_shortfall_part {
    double sum_gain; /* sum of LES_alpha - 0.5 over the tile's region cells seen at level 1 */
    size_t terms;    /* those cells */
} cov_shortfall_part_t;

/* The part of tile (tx, ty) (zero for an unallocated tile or one outside the
 * region). COV_OK, COV_EINVAL (NULL, alpha outside (0, 1]), COV_ERANGE. */
cov_status_t cov_criteria_tile_shortfall(const cov_grid_t *g, const cov_region_t *region,
                                         double alpha, int32_t tx, int32_t ty,
                                         cov_shortfall_part_t *out);
/* Both parts of tile (tx, ty) in one read of its cells (crit or les may be
 * NULL, not both; obj is read only with crit, alpha only with les): the same
 * doubles as cov_criteria_tile_part and cov_criteria_tile_shortfall.
 * COV_OK, COV_EINVAL, COV_ERANGE. */
cov_status_t cov_criteria_tile_parts(const cov_grid_t *g, const cov_region_t *region,
                                     const cov_objective_t *obj, double alpha, int32_t tx,
                                     int32_t ty, cov_criteria_part_t *crit,
                                     cov_shortfall_part_t *les);
/* The confident mean from the parts of every tile in slot order (zero parts
 * may be included or left out), for a grid of k levels: bit for bit what
 * cov_criteria_confident_mean gives. COV_OK, COV_EINVAL (NULL, k outside
 * 1..COV_K_MAX, empty region). */
cov_status_t cov_criteria_shortfall_from_parts(const cov_shortfall_part_t *parts, size_t n,
                                               const cov_region_t *region, int k,
                                               double *mean_bound);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_CRITERIA_H */
