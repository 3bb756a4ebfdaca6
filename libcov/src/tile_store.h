/*
 * tile_store.h — a grid's tile buffers and its cache of inflated cold tiles
 * (internal to libcov; the layout of a tile's values is in grid.h).
 *
 * A buffer is reference counted (grids share it, copied on write) and holds
 * either the tile's values (hot) or their compressed bytes (cold). A cold
 * buffer is never changed: a write first gives the writer a hot buffer of its
 * own. So a cold buffer's inflated copy in a grid's read cache stays right for
 * as long as that grid's slot holds the buffer. Not atomic: one thread.
 */
#ifndef LIBCOV_TILE_STORE_H
#define LIBCOV_TILE_STORE_H

#include <stddef.h>
#include <stdint.h>

#include "libcov/hist.h"
#include "libcov/tile_codec.h"

typedef struct {
    size_t refs;
    size_t z_len; /* 0: hot, data holds the values; else data holds z_len compressed bytes */
    void *data;
} tile_buf_t;

/* A hot buffer of `values` values: a copy of init, or all ones if init is NULL. */
tile_buf_t *tb_new(size_t values, const cov_q16_t *init);
/* A cold buffer holding a copy of the n > 0 compressed bytes z. */
tile_buf_t *tb_new_cold(const void *z, size_t n);
tile_buf_t *tb_ref(tile_buf_t *b);
void tb_release(tile_buf_t *b); /* NULL is a no-op */

static inline int tb_cold(const tile_buf_t *b) {
    return b->z_len != 0;
}
static inline cov_q16_t *tb_values(tile_buf_t *b) {
    return (cov_q16_t *)b->data;
}
/* Heap bytes of the buffer's data (the values, or the compressed bytes). */
size_t tb_data_bytes(const tile_buf_t *b, size_t values);

/* `work`: the codec's work space, values * 2 bytes (tc_work). */
/* Compress a hot buffer in place, through scratch (cap >= codec->bound of
 * the values' bytes). 1 compressed; 0 kept hot (it does not shrink); -1 out
 * of memory (kept hot). */
int tb_freeze(tile_buf_t *b, size_t values, const cov_tile_codec_t *c, void *scratch, size_t cap,
              void *work);
/* Inflate a cold buffer into dst (values values). 0, or -1 if its bytes are
 * corrupt (cannot happen unless memory was overwritten). */
int tb_inflate_to(const tile_buf_t *b, cov_q16_t *dst, size_t values, const cov_tile_codec_t *c,
                  void *work);
/* Make a cold buffer hot in place. 0, or -1 (out of memory; kept cold). */
int tb_thaw(tile_buf_t *b, size_t values, const cov_tile_codec_t *c, void *work);

/* ---- the read cache: inflated copies of cold buffers, LRU, bounded ------- */
typedef struct tile_cache tile_cache_t;

/* A cache for a grid of n_slots tiles, holding at most capacity (>= 2)
 * inflated tiles; the first two are allocated here, so a read never fails.
 * NULL on ENOMEM. */
tile_cache_t *tc_create(size_t n_slots, size_t capacity, size_t values,
                        const cov_tile_codec_t *codec);
void tc_destroy(tile_cache_t *c); /* NULL is a no-op */
/* The values of slot s, whose buffer b is cold: the cached copy, or b
 * inflated into the least recently used entry. Never NULL. */
const cov_q16_t *tc_get(tile_cache_t *c, size_t s, const tile_buf_t *b);
/* As tc_get, for a read that will not come back to the tile soon (a sweep
 * tile by tile): a buffer not cached is inflated into one entry kept for
 * this, so it evicts nothing and the cache does not grow. Valid until the
 * next tc_get or tc_peek. Never NULL. */
const cov_q16_t *tc_peek(tile_cache_t *c, size_t s, const tile_buf_t *b);
/* Slot s no longer holds the buffer cached for it (if any). */
void tc_forget(tile_cache_t *c, size_t s);
/* The codec's work space (values * 2 bytes), owned by the cache. */
void *tc_work(const tile_cache_t *c);
/* Heap bytes of the cache (its entries, its index and the work space). */
size_t tc_bytes(const tile_cache_t *c);
/* Inflations so far (reads that missed the cache). */
uint64_t tc_misses(const tile_cache_t *c);

#endif /* LIBCOV_TILE_STORE_H */
