/*
 * tile_zlib.c — zlib level 1 for cold tiles (tile_zlib.h). Level 1: the
 * mission's tiles are mostly saturated, and level 1 already shrinks them about
 * 10x at the highest speed (docs/benchmarks.md, the COVERAGE_TILE payload).
 */
#include "libcov/tile_zlib.h"

#include <zlib.h>

static size_t zl_bound(size_t n) {
    return (size_t)compressBound((uLong)n);
}

static size_t zl_compress(const void *src, size_t n, void *dst, size_t cap) {
    uLongf out = (uLongf)cap;
    if (compress2(dst, &out, src, (uLong)n, 1) != Z_OK)
        return 0;
    return (size_t)out;
}

static int zl_inflate(const void *src, size_t len, void *dst, size_t n) {
    uLongf out = (uLongf)n;
    if (uncompress(dst, &out, src, (uLong)len) != Z_OK || out != (uLongf)n)
        return -1;
    return 0;
}

const cov_tile_codec_t *cov_tile_codec_zlib(void) {
    static const cov_tile_codec_t codec = {"zlib-1", zl_bound, zl_compress, zl_inflate};
    return &codec;
}
