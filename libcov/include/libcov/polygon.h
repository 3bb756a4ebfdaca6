/*
 * polygon.h — the survey workspace (a polygon with optional keep-out holes)
 * and its rasterisation on a grid (a "region": the set of cells whose centres
 * lie inside). Criteria (16) and (17) are evaluated over a region.
 *
 * Inside test: even-odd rule over the outer ring and all holes, evaluated at
 * cell centres (a centre exactly on an edge may fall either side, always the
 * same side for the same input).
 */
#ifndef LIBCOV_POLYGON_H
#define LIBCOV_POLYGON_H

#include <stddef.h>
#include <stdint.h>

#include "libcov/grid.h"
#include "libcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define COV_WORKSPACE_MAX_VERTICES 4096 /* per ring */
#define COV_WORKSPACE_MAX_HOLES 64

typedef struct cov_workspace cov_workspace_t;

/* Create a workspace from its outer ring: n >= 3 vertices as x0,y0,x1,y1,...
 * (local metres), either orientation, not closed (the last vertex joins the
 * first). COV_EINVAL: NULL, n out of range, non-finite vertex, zero area. */
cov_status_t cov_workspace_create(const double *xy_m, size_t n, cov_workspace_t **out);
/* Add a keep-out hole (same form). COV_EINVAL as above or too many holes;
 * COV_ENOMEM. On failure the workspace is unchanged. */
cov_status_t cov_workspace_add_hole(cov_workspace_t *ws, const double *xy_m, size_t n);
void cov_workspace_destroy(cov_workspace_t *ws); /* NULL is a no-op */
/* Check that a ring (same form as add_hole) is a keep-out hole of ws and
 * nothing else: every vertex inside the outer ring and outside every hole
 * already added, no existing hole inside it, and none of its edges crossing an
 * edge of ws (touching at a point or along an edge is not a crossing). The
 * even-odd rule would otherwise turn the part of a hole outside the outer
 * ring, or the overlap of two holes, into workspace. *bad_vertex (may be
 * NULL) receives the first offending vertex of the ring: the vertex outside,
 * or the start of the crossing edge. COV_OK; COV_ERANGE (not a hole of ws);
 * COV_EINVAL as add_hole. Changes nothing. */
cov_status_t cov_workspace_check_hole(const cov_workspace_t *ws, const double *xy_m, size_t n,
                                      size_t *bad_vertex);

/* 1 if (x, y) is inside the outer ring and outside every hole. */
int cov_workspace_contains(const cov_workspace_t *ws, double x_m, double y_m);
/* Bounding box of the outer ring. */
void cov_workspace_bounds(const cov_workspace_t *ws, double *xmin_m, double *ymin_m, double *xmax_m,
                          double *ymax_m);
/* Area of the outer ring minus the holes (m^2). */
double cov_workspace_area_m2(const cov_workspace_t *ws);
/* Number of rings: 1 (the outer ring) + the holes. Cannot fail. */
size_t cov_workspace_ring_count(const cov_workspace_t *ws);
/* Ring i (0 the outer ring, 1.. the holes in the order they were added) as
 * x0,y0,x1,y1,... local metres, not closed, owned by ws (valid until it is
 * destroyed); *n receives its vertex count (n may be NULL). NULL (and *n = 0)
 * when i >= cov_workspace_ring_count(ws). */
const double *cov_workspace_ring(const cov_workspace_t *ws, size_t i, size_t *n);

typedef struct cov_region cov_region_t;

typedef enum cov_tile_class {
    COV_TILE_OUT = 0,    /* no cell of the tile is in the region */
    COV_TILE_FULL = 1,   /* every cell of the tile (inside the grid) is in the region */
    COV_TILE_PARTIAL = 2 /* some cells: see the mask */
} cov_tile_class_t;

/* Rasterise a workspace on a grid's geometry. Cells outside the grid are not
 * part of the region (a workspace larger than the grid is clipped: callers
 * size the grid to the workspace). COV_OK, COV_EINVAL, COV_ENOMEM. */
cov_status_t cov_region_create(const cov_grid_config_t *geom, const cov_workspace_t *ws,
                               cov_region_t **out);
void cov_region_destroy(cov_region_t *r); /* NULL is a no-op */

/* Number of cells in the region. */
size_t cov_region_cells(const cov_region_t *r);
/* 1 if cell (ix, iy) is in the region. */
int cov_region_contains_cell(const cov_region_t *r, int32_t ix, int32_t iy);
/* Class of a tile; for COV_TILE_PARTIAL *mask (may be NULL) receives 1024 bits:
 * bit (cy * 32 + cx) of the uint64 array, i.e. word (cy*32+cx)/64. */
cov_tile_class_t cov_region_tile(const cov_region_t *r, int32_t tx, int32_t ty,
                                 const uint64_t **mask);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_POLYGON_H */
