/*
 * polygon.c — workspace polygons and their rasterisation (even-odd rule).
 */
#include "libcov/polygon.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    size_t n;
    double *xy;
} ring_t;

struct cov_workspace {
    ring_t ring[1 + COV_WORKSPACE_MAX_HOLES]; /* ring[0] outer */
    size_t n_rings;
};

#define MASK_WORDS (COV_TILE_CELLS / 64)

struct cov_region {
    int32_t width, height; /* grid extent, cells */
    int32_t tiles_x, tiles_y;
    size_t cells;
    uint8_t *cls;    /* per tile */
    uint64_t **mask; /* per tile, only for PARTIAL */
};

static double ring_area(const double *xy, size_t n) {
    double a = 0.0;
    for (size_t i = 0; i < n; i++) {
        size_t j = (i + 1) % n;
        a += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
    }
    return 0.5 * a;
}

static cov_status_t ring_make(const double *xy, size_t n, ring_t *out) {
    if (!xy || n < 3 || n > COV_WORKSPACE_MAX_VERTICES)
        return COV_EINVAL;
    for (size_t i = 0; i < 2 * n; i++)
        if (!isfinite(xy[i]))
            return COV_EINVAL;
    if (!(fabs(ring_area(xy, n)) > 0.0))
        return COV_EINVAL;
    out->xy = malloc(2 * n * sizeof *out->xy);
    if (!out->xy)
        return COV_ENOMEM;
    memcpy(out->xy, xy, 2 * n * sizeof *out->xy);
    out->n = n;
    return COV_OK;
}

cov_status_t cov_workspace_create(const double *xy_m, size_t n, cov_workspace_t **out) {
    if (!out)
        return COV_EINVAL;
    cov_workspace_t *ws = calloc(1, sizeof *ws);
    if (!ws)
        return COV_ENOMEM;
    cov_status_t st = ring_make(xy_m, n, &ws->ring[0]);
    if (st != COV_OK) {
        free(ws);
        return st;
    }
    ws->n_rings = 1;
    *out = ws;
    return COV_OK;
}

cov_status_t cov_workspace_add_hole(cov_workspace_t *ws, const double *xy_m, size_t n) {
    if (!ws || ws->n_rings >= 1 + COV_WORKSPACE_MAX_HOLES)
        return COV_EINVAL;
    cov_status_t st = ring_make(xy_m, n, &ws->ring[ws->n_rings]);
    if (st == COV_OK)
        ws->n_rings++;
    return st;
}

void cov_workspace_destroy(cov_workspace_t *ws) {
    if (!ws)
        return;
    for (size_t i = 0; i < ws->n_rings; i++)
        free(ws->ring[i].xy);
    free(ws);
}

/* Crossing rule shared by contains() and the rasteriser: an edge (a, b)
 * crosses the horizontal line at y when (ay <= y) != (by <= y). */
static int ring_crossings_left_of(const ring_t *r, double x, double y) {
    int c = 0;
    for (size_t i = 0; i < r->n; i++) {
        size_t j = (i + 1) % r->n;
        double ax = r->xy[2 * i], ay = r->xy[2 * i + 1];
        double bx = r->xy[2 * j], by = r->xy[2 * j + 1];
        if ((ay <= y) != (by <= y)) {
            double xc = ax + (y - ay) / (by - ay) * (bx - ax);
            if (xc <= x)
                c ^= 1;
        }
    }
    return c;
}

/* z of (b - a) x (c - a). */
static double orient(const double *a, const double *b, const double *c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* 1 if segments pq and uv cross at a point interior to both. */
static int segments_cross(const double *p, const double *q, const double *u, const double *v) {
    const double o1 = orient(p, q, u), o2 = orient(p, q, v);
    const double o3 = orient(u, v, p), o4 = orient(u, v, q);
    return ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0)) &&
           ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0));
}

/* First edge of ring a (its start vertex) crossing an edge of ring b, or a->n. */
static size_t first_crossing(const ring_t *a, const ring_t *b) {
    for (size_t i = 0; i < a->n; i++) {
        const double *p = &a->xy[2 * i], *q = &a->xy[2 * ((i + 1) % a->n)];
        for (size_t j = 0; j < b->n; j++)
            if (segments_cross(p, q, &b->xy[2 * j], &b->xy[2 * ((j + 1) % b->n)]))
                return i;
    }
    return a->n;
}

/* The first vertex of the candidate hole that is not inside ring 0 and
 * outside rings 1.., or that starts an edge crossing one; h->n if none. */
static size_t hole_conflict(const cov_workspace_t *ws, const ring_t *h) {
    for (size_t i = 0; i < h->n; i++) {
        const double x = h->xy[2 * i], y = h->xy[2 * i + 1];
        if (!ring_crossings_left_of(&ws->ring[0], x, y))
            return i;
        for (size_t r = 1; r < ws->n_rings; r++)
            if (ring_crossings_left_of(&ws->ring[r], x, y))
                return i;
    }
    size_t first = h->n;
    for (size_t r = 0; r < ws->n_rings; r++) {
        const size_t c = first_crossing(h, &ws->ring[r]);
        first = c < first ? c : first;
        /* an existing hole wholly inside the candidate */
        if (r > 0 && ring_crossings_left_of(h, ws->ring[r].xy[0], ws->ring[r].xy[1]))
            first = 0;
    }
    return first;
}

cov_status_t cov_workspace_check_hole(const cov_workspace_t *ws, const double *xy_m, size_t n,
                                      size_t *bad_vertex) {
    ring_t h;
    if (!ws)
        return COV_EINVAL;
    cov_status_t st = ring_make(xy_m, n, &h);
    if (st != COV_OK)
        return st;
    const size_t bad = hole_conflict(ws, &h);
    free(h.xy);
    if (bad_vertex)
        *bad_vertex = bad;
    return bad < n ? COV_ERANGE : COV_OK;
}

int cov_workspace_contains(const cov_workspace_t *ws, double x_m, double y_m) {
    if (!isfinite(x_m) || !isfinite(y_m))
        return 0;
    int in = 0;
    for (size_t i = 0; i < ws->n_rings; i++)
        in ^= ring_crossings_left_of(&ws->ring[i], x_m, y_m);
    return in;
}

void cov_workspace_bounds(const cov_workspace_t *ws, double *xmin_m, double *ymin_m, double *xmax_m,
                          double *ymax_m) {
    const ring_t *r = &ws->ring[0];
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (size_t i = 0; i < r->n; i++) {
        double x = r->xy[2 * i], y = r->xy[2 * i + 1];
        if (x < x0)
            x0 = x;
        if (x > x1)
            x1 = x;
        if (y < y0)
            y0 = y;
        if (y > y1)
            y1 = y;
    }
    *xmin_m = x0;
    *ymin_m = y0;
    *xmax_m = x1;
    *ymax_m = y1;
}

double cov_workspace_area_m2(const cov_workspace_t *ws) {
    double a = fabs(ring_area(ws->ring[0].xy, ws->ring[0].n));
    for (size_t i = 1; i < ws->n_rings; i++)
        a -= fabs(ring_area(ws->ring[i].xy, ws->ring[i].n));
    return a;
}

size_t cov_workspace_ring_count(const cov_workspace_t *ws) {
    return ws->n_rings;
}

const double *cov_workspace_ring(const cov_workspace_t *ws, size_t i, size_t *n) {
    const int ok = i < ws->n_rings;
    if (n)
        *n = ok ? ws->ring[i].n : 0;
    return ok ? ws->ring[i].xy : NULL;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void cov_region_destroy(cov_region_t *r) {
    if (!r)
        return;
    if (r->mask) {
        size_t slots = (size_t)r->tiles_x * (size_t)r->tiles_y;
        for (size_t i = 0; i < slots; i++)
            free(r->mask[i]);
    }
    free(r->mask);
    free(r->cls);
    free(r);
}

cov_status_t cov_region_create(const cov_grid_config_t *geom, const cov_workspace_t *ws,
                               cov_region_t **out) {
    if (!geom || !ws || !out || !(geom->cell_m > 0.0) || geom->width_cells < 1 ||
        geom->height_cells < 1)
        return COV_EINVAL;
    cov_region_t *r = calloc(1, sizeof *r);
    if (!r)
        return COV_ENOMEM;
    r->width = geom->width_cells;
    r->height = geom->height_cells;
    r->tiles_x = (geom->width_cells + COV_TILE_SIDE - 1) / COV_TILE_SIDE;
    r->tiles_y = (geom->height_cells + COV_TILE_SIDE - 1) / COV_TILE_SIDE;
    size_t slots = (size_t)r->tiles_x * (size_t)r->tiles_y;
    r->cls = calloc(slots, 1);
    r->mask = calloc(slots, sizeof *r->mask);
    size_t total_vertices = 0;
    for (size_t i = 0; i < ws->n_rings; i++)
        total_vertices += ws->ring[i].n;
    double *xs = malloc((total_vertices + 1) * sizeof *xs);
    if (!r->cls || !r->mask || !xs) {
        free(xs);
        cov_region_destroy(r);
        return COV_ENOMEM;
    }
    double xmin, ymin, xmax, ymax;
    cov_workspace_bounds(ws, &xmin, &ymin, &xmax, &ymax);
    const double cell = geom->cell_m;
    for (int32_t iy = 0; iy < geom->height_cells; iy++) {
        double yc = geom->origin_y_m + ((double)iy + 0.5) * cell;
        if (yc < ymin || yc > ymax)
            continue;
        size_t nx = 0;
        for (size_t ri = 0; ri < ws->n_rings; ri++) {
            const ring_t *rg = &ws->ring[ri];
            for (size_t i = 0; i < rg->n; i++) {
                size_t j = (i + 1) % rg->n;
                double ax = rg->xy[2 * i], ay = rg->xy[2 * i + 1];
                double bx = rg->xy[2 * j], by = rg->xy[2 * j + 1];
                if ((ay <= yc) != (by <= yc))
                    xs[nx++] = ax + (yc - ay) / (by - ay) * (bx - ax);
            }
        }
        qsort(xs, nx, sizeof *xs, cmp_double);
        /* centre x inside iff an odd number of crossings are <= x:
         * x in [xs[2m], xs[2m+1]) */
        for (size_t m = 0; m + 1 < nx; m += 2) {
            double lo = (xs[m] - geom->origin_x_m) / cell - 0.5;
            double hi = (xs[m + 1] - geom->origin_x_m) / cell - 0.5;
            double fa = ceil(lo), fb = ceil(hi) - 1.0; /* ix >= lo, ix < hi */
            if (fa < 0.0)
                fa = 0.0;
            if (fb > (double)geom->width_cells - 1)
                fb = (double)geom->width_cells - 1;
            if (!(fa <= fb))
                continue; /* span outside the grid; fa may not fit int32_t */
            for (int32_t ix = (int32_t)fa; (double)ix <= fb; ix++) {
                /* confirm with the exact centre test the criteria would use */
                double xc = geom->origin_x_m + ((double)ix + 0.5) * cell;
                if (!cov_workspace_contains(ws, xc, yc))
                    continue;
                int32_t tx = ix / COV_TILE_SIDE, ty = iy / COV_TILE_SIDE;
                size_t s = (size_t)ty * (size_t)r->tiles_x + (size_t)tx;
                if (!r->mask[s]) {
                    r->mask[s] = calloc(MASK_WORDS, sizeof(uint64_t));
                    if (!r->mask[s]) {
                        free(xs);
                        cov_region_destroy(r);
                        return COV_ENOMEM;
                    }
                }
                unsigned bit =
                    (unsigned)((iy % COV_TILE_SIDE) * COV_TILE_SIDE + ix % COV_TILE_SIDE);
                uint64_t b = (uint64_t)1 << (bit % 64);
                if (!(r->mask[s][bit / 64] & b)) {
                    r->mask[s][bit / 64] |= b;
                    r->cells++;
                }
            }
        }
    }
    free(xs);
    /* classify: a tile whose every in-grid cell is set is FULL (mask freed) */
    for (int32_t ty = 0; ty < r->tiles_y; ty++)
        for (int32_t tx = 0; tx < r->tiles_x; tx++) {
            size_t s = (size_t)ty * (size_t)r->tiles_x + (size_t)tx;
            if (!r->mask[s]) {
                r->cls[s] = COV_TILE_OUT;
                continue;
            }
            int full = 1;
            for (int cy = 0; cy < COV_TILE_SIDE && full; cy++)
                for (int cx = 0; cx < COV_TILE_SIDE; cx++) {
                    int32_t ix = tx * COV_TILE_SIDE + cx, iy = ty * COV_TILE_SIDE + cy;
                    if (ix >= geom->width_cells || iy >= geom->height_cells)
                        continue;
                    unsigned bit = (unsigned)(cy * COV_TILE_SIDE + cx);
                    if (!(r->mask[s][bit / 64] >> (bit % 64) & 1u)) {
                        full = 0;
                        break;
                    }
                }
            if (full) {
                free(r->mask[s]);
                r->mask[s] = NULL;
                r->cls[s] = COV_TILE_FULL;
            } else {
                r->cls[s] = COV_TILE_PARTIAL;
            }
        }
    /* A FULL tile at the grid's east or north edge means "every in-grid
     * cell": consumers iterate only in-grid cells. */
    *out = r;
    return COV_OK;
}

size_t cov_region_cells(const cov_region_t *r) {
    return r->cells;
}

cov_tile_class_t cov_region_tile(const cov_region_t *r, int32_t tx, int32_t ty,
                                 const uint64_t **mask) {
    if (tx < 0 || ty < 0 || tx >= r->tiles_x || ty >= r->tiles_y)
        return COV_TILE_OUT;
    size_t s = (size_t)ty * (size_t)r->tiles_x + (size_t)tx;
    if (mask)
        *mask = r->mask[s];
    return (cov_tile_class_t)r->cls[s];
}

int cov_region_contains_cell(const cov_region_t *r, int32_t ix, int32_t iy) {
    if (ix < 0 || iy < 0 || ix >= r->width || iy >= r->height)
        return 0;
    const uint64_t *m = NULL;
    cov_tile_class_t c = cov_region_tile(r, ix / COV_TILE_SIDE, iy / COV_TILE_SIDE, &m);
    if (c == COV_TILE_FULL)
        return 1;
    if (c == COV_TILE_OUT)
        return 0;
    unsigned bit = (unsigned)((iy % COV_TILE_SIDE) * COV_TILE_SIDE + ix % COV_TILE_SIDE);
    return (int)(m[bit / 64] >> (bit % 64) & 1u);
}
