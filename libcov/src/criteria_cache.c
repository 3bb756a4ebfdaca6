/*
 * criteria_cache.c — per-tile parts of the criteria, recomputed for the tiles
 * whose stamp changed (criteria_cache.h).
 */
#include "libcov/criteria_cache.h"

#include <stdlib.h>

typedef struct {
    cov_criteria_part_t crit; /* (16), (17) */
    cov_shortfall_part_t les; /* the confident mean (valid while cache->les) */
    uint64_t stamp;           /* the tile's stamp when these were computed */
} slot_t;

struct cov_criteria_cache {
    slot_t *slot;
    size_t n;                   /* slots of slot[] */
    const cov_grid_t *grid;     /* the grid the parts are of (NULL: none) */
    const cov_region_t *region; /* ... over this region */
    cov_objective_t obj;        /* ... for this objective */
    int les;                    /* the shortfall parts are valid ... */
    double alpha;               /* ... for this alpha */
    uint64_t generation;        /* the grid's at the latest evaluation */
    size_t recomputed;
};

cov_status_t cov_criteria_cache_create(cov_criteria_cache_t **out) {
    if (!out)
        return COV_EINVAL;
    cov_criteria_cache_t *c = calloc(1, sizeof *c);
    if (!c)
        return COV_ENOMEM;
    *out = c;
    return COV_OK;
}

void cov_criteria_cache_destroy(cov_criteria_cache_t *c) {
    if (!c)
        return;
    free(c->slot);
    free(c);
}

void cov_criteria_cache_reset(cov_criteria_cache_t *c) {
    if (c)
        c->grid = NULL;
}

size_t cov_criteria_cache_recomputed(const cov_criteria_cache_t *c) {
    return c ? c->recomputed : 0;
}

static int same_objective(const cov_objective_t *a, const cov_objective_t *b) {
    return a->w_thresh == b->w_thresh && a->p2 == b->p2 && a->p1 == b->p1 && a->w_avg == b->w_avg;
}

/* 1 if every part must be computed again (the cases of criteria_cache.h). */
static int must_rescan(const cov_criteria_cache_t *c, const cov_grid_t *g,
                       const cov_region_t *region, const cov_objective_t *obj, int want_les,
                       double alpha) {
    if (!c->grid || c->grid != g || !cov_grid_has_reader(g, c))
        return 1; /* another grid, or this one assigned or restored since */
    if (c->region != region || !same_objective(&c->obj, obj))
        return 1;
    if (cov_grid_generation(g) < c->generation)
        return 1; /* cannot happen within one grid; cheap to check */
    return want_les && !(c->les && c->alpha == alpha);
}

/* slot[] sized for n slots. 0 on ENOMEM (then the cache is empty). */
static int size_slots(cov_criteria_cache_t *c, size_t n) {
    if (c->n == n)
        return 1;
    slot_t *s = realloc(c->slot, n * sizeof *s);
    if (!s) {
        free(c->slot);
        c->slot = NULL;
        c->n = 0;
        c->grid = NULL;
        return 0;
    }
    c->slot = s;
    c->n = n;
    c->grid = NULL; /* new slots hold nothing */
    return 1;
}

/* The parts of every slot whose stamp changed (of every slot if full). */
static void update_parts(cov_criteria_cache_t *c, const cov_grid_t *g, const cov_region_t *region,
                         const cov_objective_t *obj, int want_les, double alpha, int full) {
    const int32_t nx = cov_grid_tiles_x(g), ny = cov_grid_tiles_y(g);
    c->recomputed = 0;
    for (int32_t ty = 0; ty < ny; ty++)
        for (int32_t tx = 0; tx < nx; tx++) {
            slot_t *s = &c->slot[(size_t)ty * (size_t)nx + (size_t)tx];
            const uint64_t stamp = cov_grid_tile_generation(g, tx, ty);
            if (!full && stamp == s->stamp)
                continue;
            /* cannot fail: arguments checked, (tx, ty) in range */
            cov_criteria_tile_parts(g, region, obj, alpha, tx, ty, &s->crit,
                                    want_les ? &s->les : NULL);
            s->stamp = stamp;
            c->recomputed++;
        }
}

cov_status_t cov_criteria_cache_eval(cov_criteria_cache_t *c, const cov_grid_t *g,
                                     const cov_region_t *region, const cov_objective_t *obj,
                                     double alpha, cov_criteria_t *crit, double *confident_mean) {
    const int want_les = confident_mean != NULL;
    if (!c || !g || !region || !crit || cov_objective_check(obj) != COV_OK)
        return COV_EINVAL;
    if (cov_region_cells(region) == 0 || (want_les && (!(alpha > 0.0) || alpha > 1.0)))
        return COV_EINVAL;
    const size_t n = (size_t)cov_grid_tiles_x(g) * (size_t)cov_grid_tiles_y(g);
    if (!size_slots(c, n))
        return COV_ENOMEM;
    update_parts(c, g, region, obj, want_les, alpha,
                 must_rescan(c, g, region, obj, want_les, alpha));
    c->grid = g;
    c->region = region;
    c->obj = *obj;
    c->les = want_les;
    c->alpha = alpha;
    c->generation = cov_grid_generation(g);
    cov_grid_add_reader(g, c);
    /* the totals in slot order; an unallocated tile's zero parts add exactly nothing */
    cov_criteria_part_t tot = {0.0, 0, 0};
    cov_shortfall_part_t les = {0.0, 0};
    for (size_t i = 0; i < n; i++) {
        tot.sum_gain += c->slot[i].crit.sum_gain;
        tot.n16 += c->slot[i].crit.n16;
        tot.seen += c->slot[i].crit.seen;
        if (want_les) {
            les.sum_gain += c->slot[i].les.sum_gain;
            les.terms += c->slot[i].les.terms;
        }
    }
    cov_criteria_t r;
    double q = 0.0;
    cov_status_t st = cov_criteria_from_parts(&tot, 1, region, obj, &r);
    if (st == COV_OK && want_les)
        st = cov_criteria_shortfall_from_parts(&les, 1, region, cov_grid_levels_k(g), &q);
    if (st != COV_OK)
        return st;
    *crit = r;
    if (want_les)
        *confident_mean = q;
    return COV_OK;
}
