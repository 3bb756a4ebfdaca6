/*
 * grid.c — sparse tiled grid (layout in grid.h).
 */
#include "libcov/grid.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "tile_store.h"

struct cov_grid {
    cov_grid_config_t cfg;
    int32_t tiles_x, tiles_y;
    size_t tile_values; /* COV_TILE_CELLS * K */
    tile_buf_t **tile;  /* tiles_x * tiles_y slots, NULL = unallocated; a
                           buffer may be shared with other grids (tile_store.h) */
    uint64_t *stamp;    /* generation of each tile's last change */
    uint64_t generation;
    size_t allocated;
    cov_grid_write_hook_t hook; /* before every tile change (NULL: none) */
    void *hook_ctx;
    /* cold tiles (cfg.cold_codec set; else all NULL / 0) */
    int64_t *written_us; /* message time of each tile's last change */
    int64_t now_us;      /* the clock: the latest cov_grid_cool */
    tile_cache_t *cache; /* inflated copies of cold tiles, for reads */
    void *scratch;       /* compression output, cap bytes (allocated at the first cool) */
    size_t scratch_cap;
    /* last, and left out of the accounting (directory_bytes), so that
     * memory_bytes in the logs is what it was before the token existed */
    const void *reader[COV_GRID_READERS]; /* cov_grid_add_reader (NULL: free) */
    unsigned reader_next;                 /* the entry the next new token takes */
};

/* Sharing: cov_grid_tile_share, cov_grid_assign and cov_grid_clone make grids
 * point to the same buffer; every write path (cov_grid_tile_mut and the
 * functions built on it, cov_grid_tile_restore) first gives the writing grid a
 * hot buffer of its own (make_own), so sharing is never visible in a grid's
 * values or stamps. */

/* Slot s now holds b (a reference the caller hands over, or NULL). */
static void set_slot(cov_grid_t *g, size_t s, tile_buf_t *b) {
    if (g->tile[s] == b)
        return;
    tc_forget(g->cache, s);
    if (g->tile[s] && !b)
        g->allocated--;
    if (!g->tile[s] && b)
        g->allocated++;
    tb_release(g->tile[s]);
    g->tile[s] = b;
}

/* The values of slot s for reading (NULL: unallocated). */
static const cov_q16_t *read_slot(const cov_grid_t *g, size_t s) {
    tile_buf_t *b = g->tile[s];
    if (!b)
        return NULL;
    return tb_cold(b) ? tc_get(g->cache, s, b) : tb_values(b);
}

/* As read_slot, for a sweep tile by tile (tc_peek: the cache neither grows
 * nor evicts; valid until the next read of g). */
static const cov_q16_t *read_slot_once(const cov_grid_t *g, size_t s) {
    tile_buf_t *b = g->tile[s];
    if (!b)
        return NULL;
    return tb_cold(b) ? tc_peek(g->cache, s, b) : tb_values(b);
}

/* Give slot s a hot buffer of its own (a copy of a shared one, or its cold
 * one inflated). 0 on ENOMEM (then nothing changed). */
static int make_own(cov_grid_t *g, size_t s) {
    tile_buf_t *b = g->tile[s];
    if (!b || (b->refs == 1 && !tb_cold(b)))
        return 1;
    if (b->refs == 1) { /* cold, ours alone */
        tc_forget(g->cache, s);
        return tb_thaw(b, g->tile_values, g->cfg.cold_codec, tc_work(g->cache)) == 0;
    }
    tile_buf_t *c = tb_new(g->tile_values, read_slot(g, s));
    if (!c)
        return 0;
    set_slot(g, s, c);
    return 1;
}

void cov_grid_set_write_hook(cov_grid_t *g, cov_grid_write_hook_t hook, void *ctx) {
    if (!g)
        return;
    g->hook = hook;
    g->hook_ctx = hook ? ctx : NULL;
}

static void before_write(cov_grid_t *g, size_t s) {
    if (g->hook)
        g->hook(g->hook_ctx, (int32_t)(s % (size_t)g->tiles_x), (int32_t)(s / (size_t)g->tiles_x),
                read_slot(g, s));
}

/* Slot s changed now: its stamp and its date. */
static void stamp_slot(cov_grid_t *g, size_t s, uint64_t stamp) {
    g->stamp[s] = stamp;
    if (g->written_us)
        g->written_us[s] = g->now_us;
}

static tile_buf_t *adopt(const cov_grid_t *dst, const cov_grid_t *src, tile_buf_t *b);

static void forget_readers(cov_grid_t *g) {
    memset(g->reader, 0, sizeof g->reader);
}

static int cold_ok(const cov_grid_config_t *c) {
    const cov_tile_codec_t *z = c->cold_codec;
    if (!z)
        return 1;
    return z->bound && z->compress && z->inflate && c->cold_after_us > 0 &&
           c->cold_cache_tiles >= 0 && c->cold_cache_tiles <= 65536;
}

static int config_ok(const cov_grid_config_t *c) {
    cov_levels_t lv;
    return isfinite(c->origin_x_m) && isfinite(c->origin_y_m) && isfinite(c->cell_m) &&
           c->cell_m > 0.0 && c->width_cells >= 1 &&
           c->width_cells <= COV_GRID_MAX_CELLS_PER_SIDE && c->height_cells >= 1 &&
           c->height_cells <= COV_GRID_MAX_CELLS_PER_SIDE &&
           cov_levels_make(c->levels.k, c->levels.w, &lv) == COV_OK && cold_ok(c);
}

static size_t n_slots(const cov_grid_t *g) {
    return (size_t)g->tiles_x * (size_t)g->tiles_y;
}

/* The cold-tile state of a grid whose config has a codec. 0 on ENOMEM. */
static int create_cold(cov_grid_t *g) {
    if (!g->cfg.cold_codec)
        return 1;
    /* default: a row or a column of tiles (a raster sweep inflates each tile once) + 16 */
    const int32_t side = g->tiles_x > g->tiles_y ? g->tiles_x : g->tiles_y;
    const int32_t n = g->cfg.cold_cache_tiles ? g->cfg.cold_cache_tiles : side + 16;
    g->written_us = calloc(n_slots(g), sizeof *g->written_us);
    g->cache = tc_create(n_slots(g), (size_t)n, g->tile_values, g->cfg.cold_codec);
    return g->written_us && g->cache;
}

cov_status_t cov_grid_create(const cov_grid_config_t *cfg, cov_grid_t **out) {
    if (!cfg || !out || !config_ok(cfg))
        return COV_EINVAL;
    cov_grid_t *g = calloc(1, sizeof *g);
    if (!g)
        return COV_ENOMEM;
    g->cfg = *cfg;
    g->tiles_x = (cfg->width_cells + COV_TILE_SIDE - 1) / COV_TILE_SIDE;
    g->tiles_y = (cfg->height_cells + COV_TILE_SIDE - 1) / COV_TILE_SIDE;
    g->tile_values = (size_t)COV_TILE_CELLS * (size_t)cfg->levels.k;
    g->tile = calloc(n_slots(g), sizeof *g->tile);
    g->stamp = calloc(n_slots(g), sizeof *g->stamp);
    if (!g->tile || !g->stamp || !create_cold(g)) {
        cov_grid_destroy(g);
        return COV_ENOMEM;
    }
    *out = g;
    return COV_OK;
}

void cov_grid_destroy(cov_grid_t *g) {
    if (!g)
        return;
    if (g->tile)
        for (size_t i = 0; i < n_slots(g); i++)
            tb_release(g->tile[i]);
    free(g->tile);
    free(g->stamp);
    free(g->written_us);
    tc_destroy(g->cache);
    free(g->scratch);
    free(g);
}

static int same_geometry(const cov_grid_t *a, const cov_grid_t *b) {
    const cov_grid_config_t *x = &a->cfg, *y = &b->cfg;
    if (x->origin_x_m != y->origin_x_m || x->origin_y_m != y->origin_y_m ||
        x->cell_m != y->cell_m || x->width_cells != y->width_cells ||
        x->height_cells != y->height_cells || x->levels.k != y->levels.k)
        return 0;
    for (int k = 0; k < x->levels.k; k++)
        if (x->levels.w[k] != y->levels.w[k])
            return 0;
    return 1;
}

cov_status_t cov_grid_assign(cov_grid_t *dst, const cov_grid_t *src) {
    if (!dst || !src || !same_geometry(dst, src))
        return COV_EINVAL;
    if (dst == src)
        return COV_OK;
    forget_readers(dst); /* stamps from src's counter: equal no longer means unchanged */
    for (size_t i = 0; i < n_slots(src); i++) { /* share src's buffers: no copy until a write */
        tile_buf_t *b = src->tile[i];
        if (dst->tile[i] != b) {
            tile_buf_t *c = b ? adopt(dst, src, b) : NULL;
            if (b && !c)
                return COV_ENOMEM;
            set_slot(dst, i, c);
        }
        dst->stamp[i] = src->stamp[i];
        if (dst->written_us)
            dst->written_us[i] = src->written_us ? src->written_us[i] : dst->now_us;
    }
    dst->generation = src->generation;
    if (src->now_us > dst->now_us)
        dst->now_us = src->now_us;
    return COV_OK;
}
cov_status_t cov_grid_clone(const cov_grid_t *src, cov_grid_t **out) {
    if (!src || !out)
        return COV_EINVAL;
    cov_grid_t *g = NULL;
    cov_status_t st = cov_grid_create(&src->cfg, &g);
    if (st != COV_OK)
        return st;
    st = cov_grid_assign(g, src);
    if (st != COV_OK) {
        cov_grid_destroy(g);
        return st;
    }
    *out = g;
    return COV_OK;
}

static int tile_all_ones(const cov_q16_t *t, size_t n) {
    if (!t)
        return 1;
    for (size_t i = 0; i < n; i++)
        if (t[i] != COV_Q16_ONE)
            return 0;
    return 1;
}

int cov_grid_equal(const cov_grid_t *a, const cov_grid_t *b) {
    if (!a || !b || !same_geometry(a, b))
        return 0;
    const int same_codec = a->cfg.cold_codec && a->cfg.cold_codec == b->cfg.cold_codec;
    for (size_t i = 0; i < n_slots(a); i++) {
        const tile_buf_t *ta = a->tile[i], *tb = b->tile[i];
        if (ta == tb)
            continue; /* the same buffer (or both unallocated) */
        if (same_codec && ta && tb && tb_cold(ta) && tb_cold(tb)) {
            /* a codec's output is a function of its input: the same values
             * give the same bytes, other bytes mean other values */
            if (ta->z_len != tb->z_len || memcmp(ta->data, tb->data, ta->z_len) != 0)
                return 0;
            continue;
        }
        const cov_q16_t *x = read_slot_once(a, i), *y = read_slot_once(b, i);
        if (x && y) {
            if (memcmp(x, y, a->tile_values * sizeof *x) != 0)
                return 0;
        } else if (!tile_all_ones(x, a->tile_values) || !tile_all_ones(y, a->tile_values)) {
            return 0;
        }
    }
    return 1;
}

const cov_grid_config_t *cov_grid_config(const cov_grid_t *g) {
    return &g->cfg;
}
int cov_grid_levels_k(const cov_grid_t *g) {
    return g->cfg.levels.k;
}
int32_t cov_grid_tiles_x(const cov_grid_t *g) {
    return g->tiles_x;
}
int32_t cov_grid_tiles_y(const cov_grid_t *g) {
    return g->tiles_y;
}
size_t cov_grid_tiles_allocated(const cov_grid_t *g) {
    return g->allocated;
}
size_t cov_grid_tile_bytes(const cov_grid_t *g) {
    return g->tile_values * sizeof(cov_q16_t);
}
uint64_t cov_grid_generation(const cov_grid_t *g) {
    return g->generation;
}

/* The grid's own heap bytes without its tiles: the struct, the directory and
 * the cold-tile state. */
/* A grid without a codec counts its struct without the cold-tile fields, so
 * that its accounting (and COVERAGE_STATUS memory_bytes in the logs) is what
 * it was before cold tiles existed. */
#define ACCOUNTED_BYTES offsetof(cov_grid_t, reader)
#define COLD_FIELDS_BYTES                                                                          \
    (ACCOUNTED_BYTES - offsetof(cov_grid_t, written_us) + sizeof(cov_grid_config_t) -              \
     offsetof(cov_grid_config_t, cold_codec))

static size_t directory_bytes(const cov_grid_t *g) {
    size_t b = ACCOUNTED_BYTES + n_slots(g) * (sizeof *g->tile + sizeof *g->stamp);
    if (!g->written_us)
        b -= COLD_FIELDS_BYTES;
    if (g->written_us)
        b += n_slots(g) * sizeof *g->written_us + tc_bytes(g->cache) + g->scratch_cap;
    return b;
}

size_t cov_grid_memory_bytes(const cov_grid_t *g) {
    if (!g->cache) /* every tile hot */
        return directory_bytes(g) + g->allocated * cov_grid_tile_bytes(g);
    size_t bytes = directory_bytes(g);
    for (size_t i = 0; i < n_slots(g); i++)
        if (g->tile[i])
            bytes += tb_data_bytes(g->tile[i], g->tile_values);
    return bytes;
}

cov_status_t cov_grid_set_generation(cov_grid_t *g, uint64_t generation) {
    if (!g || generation < g->generation)
        return COV_EINVAL;
    g->generation = generation;
    return COV_OK;
}

cov_status_t cov_grid_locate(const cov_grid_t *g, double x_m, double y_m, int32_t *ix,
                             int32_t *iy) {
    if (!g || !ix || !iy || !isfinite(x_m) || !isfinite(y_m))
        return COV_EINVAL;
    double fx = floor((x_m - g->cfg.origin_x_m) / g->cfg.cell_m);
    double fy = floor((y_m - g->cfg.origin_y_m) / g->cfg.cell_m);
    if (fx < 0.0 || fy < 0.0 || fx >= (double)g->cfg.width_cells ||
        fy >= (double)g->cfg.height_cells)
        return COV_ERANGE;
    *ix = (int32_t)fx;
    *iy = (int32_t)fy;
    return COV_OK;
}

void cov_grid_cell_center(const cov_grid_t *g, int32_t ix, int32_t iy, double *x_m, double *y_m) {
    *x_m = g->cfg.origin_x_m + ((double)ix + 0.5) * g->cfg.cell_m;
    *y_m = g->cfg.origin_y_m + ((double)iy + 0.5) * g->cfg.cell_m;
}

static int tile_in_range(const cov_grid_t *g, int32_t tx, int32_t ty) {
    return tx >= 0 && ty >= 0 && tx < g->tiles_x && ty < g->tiles_y;
}

static size_t slot(const cov_grid_t *g, int32_t tx, int32_t ty) {
    return (size_t)ty * (size_t)g->tiles_x + (size_t)tx;
}

/* Slot s allocated (all ones if it was not); its buffer may be shared or cold. */
static int alloc_tile(cov_grid_t *g, size_t s) {
    if (!g->tile[s]) {
        tile_buf_t *b = tb_new(g->tile_values, NULL);
        if (!b)
            return 0;
        set_slot(g, s, b);
    }
    return 1;
}

cov_status_t cov_grid_tile_reserve(cov_grid_t *g, int32_t tx, int32_t ty) {
    if (!g)
        return COV_EINVAL;
    if (!tile_in_range(g, tx, ty))
        return COV_ERANGE;
    size_t s = slot(g, tx, ty);
    if (!g->tile[s])
        before_write(g, s);
    return alloc_tile(g, s) ? COV_OK : COV_ENOMEM;
}

int cov_grid_tile_allocated(const cov_grid_t *g, int32_t tx, int32_t ty) {
    return g && tile_in_range(g, tx, ty) && g->tile[slot(g, tx, ty)] != NULL;
}

const cov_q16_t *cov_grid_tile(const cov_grid_t *g, int32_t tx, int32_t ty) {
    if (!g || !tile_in_range(g, tx, ty))
        return NULL;
    return read_slot(g, slot(g, tx, ty));
}

const cov_q16_t *cov_grid_tile_once(const cov_grid_t *g, int32_t tx, int32_t ty) {
    if (!g || !tile_in_range(g, tx, ty))
        return NULL;
    return read_slot_once(g, slot(g, tx, ty));
}

cov_q16_t *cov_grid_tile_mut(cov_grid_t *g, int32_t tx, int32_t ty) {
    if (!g || !tile_in_range(g, tx, ty))
        return NULL;
    size_t s = slot(g, tx, ty);
    if (!make_own(g, s)) /* first: a cold tile is inflated once, for the hook and the write */
        return NULL;
    before_write(g, s);
    if (!alloc_tile(g, s))
        return NULL;
    stamp_slot(g, s, ++g->generation);
    return tb_values(g->tile[s]);
}

/* src's buffer b for slot s of dst: shared, or, for a grid that keeps no
 * cold tiles, a hot copy of a cold one. NULL on ENOMEM. */
static tile_buf_t *adopt(const cov_grid_t *dst, const cov_grid_t *src, tile_buf_t *b) {
    if (dst->cache || !tb_cold(b))
        return tb_ref(b);
    tile_buf_t *c = tb_new(src->tile_values, NULL);
    if (c && tb_inflate_to(b, tb_values(c), src->tile_values, src->cfg.cold_codec,
                           tc_work(src->cache)) != 0) {
        tb_release(c);
        return NULL;
    }
    return c;
}

cov_status_t cov_grid_tile_share(cov_grid_t *dst, const cov_grid_t *src, int32_t tx, int32_t ty) {
    if (!dst || !src || !same_geometry(dst, src))
        return COV_EINVAL;
    if (!tile_in_range(dst, tx, ty))
        return COV_ERANGE;
    if (dst == src)
        return COV_OK;
    size_t s = slot(dst, tx, ty);
    tile_buf_t *t = src->tile[s];
    if (!t)
        return cov_grid_tile_drop(dst, tx, ty);
    before_write(dst, s);
    if (dst->tile[s] != t) {
        tile_buf_t *b = adopt(dst, src, t);
        if (!b)
            return COV_ENOMEM;
        set_slot(dst, s, b);
    }
    stamp_slot(dst, s, ++dst->generation);
    return COV_OK;
}

size_t cov_grid_memory_bytes_of(const cov_grid_t *const *grids, size_t n) {
    if (!grids || n == 0 || !grids[0])
        return 0;
    size_t bytes = 0;
    for (size_t j = 0; j < n; j++) {
        if (!grids[j] || !same_geometry(grids[0], grids[j]))
            return 0;
        bytes += directory_bytes(grids[j]);
    }
    const size_t values = grids[0]->tile_values;
    for (size_t i = 0; i < n_slots(grids[0]); i++)
        for (size_t j = 0; j < n; j++) {
            const tile_buf_t *t = grids[j]->tile[i];
            if (!t)
                continue;
            size_t prev = 0;
            while (prev < j && grids[prev]->tile[i] != t)
                prev++;
            if (prev == j)
                bytes += tb_data_bytes(t, values); /* first grid holding this buffer */
        }
    return bytes;
}

int cov_grid_tile_same(const cov_grid_t *a, const cov_grid_t *b, int32_t tx, int32_t ty) {
    if (!a || !b || !same_geometry(a, b) || !tile_in_range(a, tx, ty))
        return 0;
    return a->tile[slot(a, tx, ty)] == b->tile[slot(b, tx, ty)];
}

size_t cov_grid_tiles_shared_with(const cov_grid_t *a, const cov_grid_t *b) {
    if (!a || !b || !same_geometry(a, b))
        return 0;
    size_t n = 0;
    for (size_t i = 0; i < n_slots(a); i++)
        if (a->tile[i] && a->tile[i] == b->tile[i])
            n++;
    return n;
}

cov_status_t cov_grid_tile_set(cov_grid_t *g, int32_t tx, int32_t ty, const cov_q16_t *data) {
    if (!g || !data)
        return COV_EINVAL;
    if (!tile_in_range(g, tx, ty))
        return COV_ERANGE;
    size_t s = slot(g, tx, ty);
    tile_buf_t *b = g->tile[s];
    if (b && (b->refs > 1 || tb_cold(b))) { /* a buffer of its own, not a thawed copy */
        tile_buf_t *c = tb_new(g->tile_values, data);
        if (!c)
            return COV_ENOMEM;
        before_write(g, s);
        set_slot(g, s, c);
        stamp_slot(g, s, ++g->generation);
        return COV_OK;
    }
    cov_q16_t *t = cov_grid_tile_mut(g, tx, ty);
    if (!t)
        return COV_ENOMEM;
    memcpy(t, data, g->tile_values * sizeof *t);
    return COV_OK;
}

cov_status_t cov_grid_tile_set_cold(cov_grid_t *g, int32_t tx, int32_t ty, const void *z,
                                    size_t len) {
    if (!g || !z || !g->cache || len == 0 || len >= g->tile_values * sizeof(cov_q16_t))
        return COV_EINVAL;
    if (!tile_in_range(g, tx, ty))
        return COV_ERANGE;
    tile_buf_t *b = tb_new_cold(z, len);
    if (!b)
        return COV_ENOMEM;
    size_t s = slot(g, tx, ty);
    before_write(g, s);
    set_slot(g, s, b);
    stamp_slot(g, s, ++g->generation);
    return COV_OK;
}

cov_status_t cov_grid_tile_drop(cov_grid_t *g, int32_t tx, int32_t ty) {
    if (!g)
        return COV_EINVAL;
    if (!tile_in_range(g, tx, ty))
        return COV_ERANGE;
    size_t s = slot(g, tx, ty);
    if (g->tile[s]) {
        before_write(g, s);
        set_slot(g, s, NULL);
        stamp_slot(g, s, ++g->generation);
    }
    return COV_OK;
}

cov_status_t cov_grid_tile_restore(cov_grid_t *g, int32_t tx, int32_t ty, const cov_q16_t *data,
                                   uint64_t stamp) {
    if (!g || !data)
        return COV_EINVAL;
    if (!tile_in_range(g, tx, ty))
        return COV_ERANGE;
    size_t s = slot(g, tx, ty);
    if (!make_own(g, s))
        return COV_ENOMEM;
    before_write(g, s);
    if (!alloc_tile(g, s))
        return COV_ENOMEM;
    memcpy(tb_values(g->tile[s]), data, g->tile_values * sizeof(cov_q16_t));
    stamp_slot(g, s, stamp);
    if (stamp > g->generation)
        g->generation = stamp;
    forget_readers(g); /* a stamp from outside the counter */
    return COV_OK;
}

void cov_grid_add_reader(const cov_grid_t *g, const void *token) {
    if (!g || !token || cov_grid_has_reader(g, token))
        return;
    /* bookkeeping (grid.h); every grid is allocated non-const, so writing through
     * the cast is defined (through uintptr_t: the cast is deliberate) */
    cov_grid_t *w = (cov_grid_t *)(uintptr_t)g;
    w->reader[w->reader_next] = token;
    w->reader_next = (w->reader_next + 1) % COV_GRID_READERS;
}

int cov_grid_has_reader(const cov_grid_t *g, const void *token) {
    for (int i = 0; g && token && i < COV_GRID_READERS; i++)
        if (g->reader[i] == token)
            return 1;
    return 0;
}

uint64_t cov_grid_tile_generation(const cov_grid_t *g, int32_t tx, int32_t ty) {
    if (!g || !tile_in_range(g, tx, ty))
        return 0;
    return g->stamp[slot(g, tx, ty)];
}

static int cell_in_range(const cov_grid_t *g, int32_t ix, int32_t iy) {
    return ix >= 0 && iy >= 0 && ix < g->cfg.width_cells && iy < g->cfg.height_cells;
}

static size_t cell_offset(const cov_grid_t *g, int32_t ix, int32_t iy) {
    size_t c = (size_t)(iy % COV_TILE_SIDE) * COV_TILE_SIDE + (size_t)(ix % COV_TILE_SIDE);
    return c * (size_t)g->cfg.levels.k;
}

const cov_q16_t *cov_grid_cell(const cov_grid_t *g, int32_t ix, int32_t iy) {
    if (!g || !cell_in_range(g, ix, iy))
        return NULL;
    const cov_q16_t *t = read_slot(g, slot(g, ix / COV_TILE_SIDE, iy / COV_TILE_SIDE));
    return t ? t + cell_offset(g, ix, iy) : NULL;
}

cov_q16_t *cov_grid_cell_mut(cov_grid_t *g, int32_t ix, int32_t iy) {
    if (!g || !cell_in_range(g, ix, iy))
        return NULL;
    cov_q16_t *t = cov_grid_tile_mut(g, ix / COV_TILE_SIDE, iy / COV_TILE_SIDE);
    return t ? t + cell_offset(g, ix, iy) : NULL;
}

int cov_grid_next_tile(const cov_grid_t *g, size_t *cursor, int32_t *tx, int32_t *ty) {
    for (size_t i = *cursor; i < n_slots(g); i++) {
        if (g->tile[i]) {
            *tx = (int32_t)(i % (size_t)g->tiles_x);
            *ty = (int32_t)(i / (size_t)g->tiles_x);
            *cursor = i + 1;
            return 1;
        }
    }
    *cursor = n_slots(g);
    return 0;
}

/* ---- cold tiles ------------------------------------------------------------ */

cov_status_t cov_grid_cool(cov_grid_t *g, int64_t now_utime, size_t *cooled) {
    if (cooled)
        *cooled = 0;
    if (!g || now_utime < g->now_us)
        return COV_EINVAL;
    g->now_us = now_utime;
    if (!g->cache)
        return COV_OK;
    const cov_tile_codec_t *z = g->cfg.cold_codec;
    if (!g->scratch) {
        const size_t cap = z->bound(cov_grid_tile_bytes(g));
        if (!(g->scratch = malloc(cap)))
            return COV_ENOMEM;
        g->scratch_cap = cap;
    }
    const int64_t cutoff = now_utime - g->cfg.cold_after_us;
    for (size_t i = 0; i < n_slots(g); i++) {
        tile_buf_t *b = g->tile[i];
        if (!b || tb_cold(b) || g->written_us[i] >= cutoff)
            continue;
        const int r =
            tb_freeze(b, g->tile_values, z, g->scratch, g->scratch_cap, tc_work(g->cache));
        if (r < 0)
            return COV_ENOMEM;
        if (r == 0)
            g->written_us[i] = now_utime; /* does not shrink: try again after cold_after_us */
        else if (cooled)
            (*cooled)++;
    }
    return COV_OK;
}

size_t cov_grid_tiles_cold(const cov_grid_t *g) {
    size_t n = 0;
    for (size_t i = 0; g && i < n_slots(g); i++)
        if (g->tile[i] && tb_cold(g->tile[i]))
            n++;
    return n;
}

uint64_t cov_grid_cold_inflations(const cov_grid_t *g) {
    return g ? tc_misses(g->cache) : 0;
}
