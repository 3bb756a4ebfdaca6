/*
 * tile_store.c — tile buffers and the read cache (tile_store.h).
 */
#include "tile_store.h"

#include <stdlib.h>
#include <string.h>

tile_buf_t *tb_new(size_t values, const cov_q16_t *init) {
    tile_buf_t *b = malloc(sizeof *b);
    cov_q16_t *v = malloc(values * sizeof *v);
    if (!b || !v) {
        free(b);
        free(v);
        return NULL;
    }
    if (init)
        memcpy(v, init, values * sizeof *v);
    else
        for (size_t i = 0; i < values; i++)
            v[i] = COV_Q16_ONE;
    b->refs = 1;
    b->z_len = 0;
    b->data = v;
    return b;
}

tile_buf_t *tb_new_cold(const void *z, size_t n) {
    tile_buf_t *b = malloc(sizeof *b);
    void *d = malloc(n);
    if (!b || !d) {
        free(b);
        free(d);
        return NULL;
    }
    memcpy(d, z, n);
    b->refs = 1;
    b->z_len = n;
    b->data = d;
    return b;
}

tile_buf_t *tb_ref(tile_buf_t *b) {
    b->refs++;
    return b;
}

void tb_release(tile_buf_t *b) {
    if (!b || --b->refs > 0)
        return;
    free(b->data);
    free(b);
}

size_t tb_data_bytes(const tile_buf_t *b, size_t values) {
    return tb_cold(b) ? b->z_len : values * sizeof(cov_q16_t);
}

int tb_freeze(tile_buf_t *b, size_t values, const cov_tile_codec_t *c, void *scratch, size_t cap,
              void *work) {
    const size_t raw = values * sizeof(cov_q16_t);
    const size_t n = c->compress(b->data, raw, scratch, cap, work);
    if (n == 0 || n >= raw)
        return 0; /* keeping it hot costs no more memory than compressed */
    void *z = malloc(n);
    if (!z)
        return -1;
    memcpy(z, scratch, n);
    free(b->data);
    b->data = z;
    b->z_len = n;
    return 1;
}

int tb_inflate_to(const tile_buf_t *b, cov_q16_t *dst, size_t values, const cov_tile_codec_t *c,
                  void *work) {
    return c->inflate(b->data, b->z_len, dst, values * sizeof *dst, work);
}

int tb_thaw(tile_buf_t *b, size_t values, const cov_tile_codec_t *c, void *work) {
    cov_q16_t *v = malloc(values * sizeof *v);
    if (!v)
        return -1;
    if (tb_inflate_to(b, v, values, c, work) != 0) {
        free(v);
        return -1;
    }
    free(b->data);
    b->data = v;
    b->z_len = 0;
    return 0;
}

/* ---- read cache ------------------------------------------------------------
 * entry i holds the inflated values of slot entry[i].slot's buffer
 * entry[i].buf; at[s] is 1 + the entry of slot s, 0 if none. Entries are
 * allocated as needed up to capacity; past it the least recently used one
 * (smallest `used`) is reused. */
typedef struct {
    size_t slot;
    const tile_buf_t *buf; /* NULL: free */
    uint64_t used;
    cov_q16_t *values;
} cache_entry_t;

struct tile_cache {
    size_t values, capacity, n_entries;
    const cov_tile_codec_t *codec;
    uint64_t clock, misses;
    cache_entry_t *entry; /* capacity entries, n_entries of them with values */
    uint32_t *at;         /* per slot */
    size_t n_slots;
    void *work;        /* the codec's work space, values * 2 bytes */
    cov_q16_t *peeked; /* tc_peek's tile (values) */
};

static int add_entry(tile_cache_t *c) {
    cov_q16_t *v = malloc(c->values * sizeof *v);
    if (!v)
        return 0;
    c->entry[c->n_entries].values = v;
    c->entry[c->n_entries].buf = NULL;
    c->n_entries++;
    return 1;
}

tile_cache_t *tc_create(size_t n_slots, size_t capacity, size_t values,
                        const cov_tile_codec_t *codec) {
    tile_cache_t *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->values = values;
    c->capacity = capacity < 2 ? 2 : capacity;
    c->codec = codec;
    c->n_slots = n_slots;
    c->entry = calloc(c->capacity, sizeof *c->entry);
    c->at = calloc(n_slots, sizeof *c->at);
    c->work = malloc(values * sizeof(cov_q16_t));
    c->peeked = malloc(values * sizeof(cov_q16_t));
    if (!c->entry || !c->at || !c->work || !c->peeked || !add_entry(c) || !add_entry(c)) {
        tc_destroy(c);
        return NULL;
    }
    return c;
}

void tc_destroy(tile_cache_t *c) {
    if (!c)
        return;
    if (c->entry)
        for (size_t i = 0; i < c->n_entries; i++)
            free(c->entry[i].values);
    free(c->entry);
    free(c->at);
    free(c->work);
    free(c->peeked);
    free(c);
}

void tc_forget(tile_cache_t *c, size_t s) {
    if (!c || !c->at[s])
        return;
    c->entry[c->at[s] - 1].buf = NULL;
    c->at[s] = 0;
}

/* The entry to fill: a free one, a new one, or the least recently used. */
static size_t victim(tile_cache_t *c) {
    size_t best = 0;
    for (size_t i = 0; i < c->n_entries; i++) {
        if (!c->entry[i].buf)
            return i;
        if (c->entry[i].used < c->entry[best].used)
            best = i;
    }
    if (c->n_entries < c->capacity && add_entry(c))
        return c->n_entries - 1;
    return best;
}

/* b's values into dst; a buffer that does not inflate (corrupt memory) reads
 * as nothing seen, never as more. Counted as a miss. */
static void inflate_or_ones(tile_cache_t *c, const tile_buf_t *b, cov_q16_t *dst) {
    if (tb_inflate_to(b, dst, c->values, c->codec, c->work) != 0)
        for (size_t k = 0; k < c->values; k++)
            dst[k] = COV_Q16_ONE;
    c->misses++;
}

const cov_q16_t *tc_peek(tile_cache_t *c, size_t s, const tile_buf_t *b) {
    if (c->at[s] && c->entry[c->at[s] - 1].buf == b)
        return c->entry[c->at[s] - 1].values;
    inflate_or_ones(c, b, c->peeked);
    return c->peeked;
}

const cov_q16_t *tc_get(tile_cache_t *c, size_t s, const tile_buf_t *b) {
    if (c->at[s]) {
        cache_entry_t *e = &c->entry[c->at[s] - 1];
        if (e->buf == b) {
            e->used = ++c->clock;
            return e->values;
        }
        tc_forget(c, s);
    }
    const size_t i = victim(c);
    cache_entry_t *e = &c->entry[i];
    if (e->buf)
        c->at[e->slot] = 0;
    inflate_or_ones(c, b, e->values);
    e->slot = s;
    e->buf = b;
    e->used = ++c->clock;
    c->at[s] = (uint32_t)(i + 1);
    return e->values;
}

size_t tc_bytes(const tile_cache_t *c) {
    if (!c)
        return 0;
    return sizeof *c + c->capacity * sizeof *c->entry + c->n_slots * sizeof *c->at +
           (c->n_entries + 2) * c->values * sizeof(cov_q16_t); /* + work, peeked */
}

void *tc_work(const tile_cache_t *c) {
    return c->work;
}

uint64_t tc_misses(const tile_cache_t *c) {
    return c ? c->misses : 0;
}
