/*
 * criteria_cache.h — criteria (16), (17) and the confident mean, evaluated
 * again after a change of the map at the cost of the tiles that changed.
 *
 * A decision of the planner and its stopping rule read the criteria of the
 * whole workspace; on a 2 km x 2 km map at 0.5 m that is 16 M cells, while a
 * track changes a few hundred tiles. The cache keeps each tile's parts
 * (cov_criteria_tile_part, cov_criteria_tile_shortfall) with the tile's stamp
 * (grid.h) and recomputes only the tiles whose stamp changed; the totals are
 * then summed from the parts in slot order, the grouping cov_criteria_eval and
 * cov_criteria_confident_mean use, so the results are the same doubles as a
 * full evaluation, bit for bit.
 *
 * When a part can be trusted: the stamps mean "unchanged" only within one
 * grid (grid.h, the reader token). The cache evaluates everything again when
 * the grid is not the one of its previous call (another pointer, or the same
 * address without the cache's token: a new grid, one assigned or restored
 * since, or one that more than COV_GRID_READERS other readers marked since), when the region,
 * objective or alpha differ from that call's, or when the grid's generation went down. The caller
 * keeps the region unchanged while it passes the same pointer (the region is read, not copied).
 *
 * A write through a pointer from cov_grid_tile_mut / cov_grid_cell_mut is
 * stamped when the pointer is taken: write before the next evaluation.
 *
 * Memory: per tile slot of the grid, 48 bytes (allocated at the first
 * evaluation and when the grid's tile count changes). Not thread-safe: one
 * cache per thread, and the grid's own rules (grid.h).
 */
#ifndef LIBCOV_CRITERIA_CACHE_H
#define LIBCOV_CRITERIA_CACHE_H

#include <stddef.h>

#include "libcov/criteria.h"
#include "libcov/grid.h"
#include "libcov/polygon.h"
#include "libcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cov_criteria_cache cov_criteria_cache_t;

/* An empty cache (its first evaluation is a full one). COV_OK, COV_EINVAL
 * (out NULL), COV_ENOMEM. */
cov_status_t cov_criteria_cache_create(cov_criteria_cache_t **out);
/* NULL is a no-op. The grids it evaluated keep its token (harmless: a token
 * is only compared, never followed, and a new cache at its address starts
 * with no grid). */
void cov_criteria_cache_destroy(cov_criteria_cache_t *c);

/* Criteria (16), (17) of g over region with obj (as cov_criteria_eval) and,
 * if confident_mean is not NULL, its confident mean at alpha (as
 * cov_criteria_confident_mean; alpha is not read when it is NULL). The region
 * must have been built on g's geometry. Adds the cache's token to g.
 * COV_OK; COV_EINVAL (NULL c, g, region or crit, bad objective, alpha outside
 * (0, 1], empty region); COV_ENOMEM (the cache is emptied: the next call is a
 * full evaluation). On failure *crit and *confident_mean are unchanged. */
cov_status_t cov_criteria_cache_eval(cov_criteria_cache_t *c, const cov_grid_t *g,
                                     const cov_region_t *region, const cov_objective_t *obj,
                                     double alpha, cov_criteria_t *crit, double *confident_mean);

/* Forget every part: the next evaluation is a full one. NULL is a no-op. */
void cov_criteria_cache_reset(cov_criteria_cache_t *c);

/* Tiles whose parts the latest evaluation computed (allocated or not; a full
 * evaluation computes every slot). 0 for NULL or before any. */
size_t cov_criteria_cache_recomputed(const cov_criteria_cache_t *c);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_CRITERIA_CACHE_H */
