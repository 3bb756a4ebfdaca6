/*
 * tile_zstd.c — zstd level 1 for cold tiles (tile_zstd.h), of the byte
 * planes of tile_planes.h.
 */
#include "libcov/tile_zstd.h"

#include <pthread.h>
#include <stdlib.h>
#include <zstd.h>

#include "tile_planes.h"

/* Per thread, reused: a context per call would allocate ~100 KB each time.
 * Each tile is one whole frame, so the bytes do not depend on what the
 * thread compressed before. */
typedef struct {
    ZSTD_CCtx *c;
    ZSTD_DCtx *d;
} zs_ctx_t;

static pthread_key_t zs_key;
static pthread_once_t zs_once = PTHREAD_ONCE_INIT;
static int zs_key_ok;

static void zs_free(void *p) {
    zs_ctx_t *x = p;
    ZSTD_freeCCtx(x->c);
    ZSTD_freeDCtx(x->d);
    free(x);
}

static void zs_make_key(void) {
    zs_key_ok = pthread_key_create(&zs_key, zs_free) == 0;
}

/* This thread's contexts, made on first use; NULL on ENOMEM. */
static zs_ctx_t *zs_ctx(void) {
    pthread_once(&zs_once, zs_make_key);
    if (!zs_key_ok)
        return NULL;
    zs_ctx_t *x = pthread_getspecific(zs_key);
    if (x)
        return x;
    x = calloc(1, sizeof *x);
    if (!x)
        return NULL;
    x->c = ZSTD_createCCtx();
    x->d = ZSTD_createDCtx();
    if (!x->c || !x->d || pthread_setspecific(zs_key, x) != 0) {
        zs_free(x);
        return NULL;
    }
    return x;
}

static size_t zs_bound(size_t n) {
    return ZSTD_compressBound(n);
}

static size_t zs_compress(const void *src, size_t n, void *dst, size_t cap, void *work) {
    zs_ctx_t *x = zs_ctx();
    if (!x || !tp_whole_tiles(n))
        return 0; /* kept hot */
    tp_to_planes(src, n, work);
    const size_t len = ZSTD_compressCCtx(x->c, dst, cap, work, n, 1);
    return ZSTD_isError(len) ? 0 : len;
}

static int zs_inflate(const void *src, size_t len, void *dst, size_t n, void *work) {
    zs_ctx_t *x = zs_ctx();
    if (!x || !tp_whole_tiles(n) || ZSTD_getFrameContentSize(src, len) != n ||
        ZSTD_decompressDCtx(x->d, work, n, src, len) != n)
        return -1;
    tp_from_planes(work, n, dst);
    return 0;
}

const cov_tile_codec_t *cov_tile_codec_zstd(void) {
    static const cov_tile_codec_t codec = {"zstd-1-planes", zs_bound, zs_compress, zs_inflate};
    return &codec;
}
