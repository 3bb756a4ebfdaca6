/*
 * tile_zlib.c — zlib level 1 for cold tiles (tile_zlib.h), of the byte
 * planes of tile_planes.h.
 */
#include "libcov/tile_zlib.h"

#include <zlib.h>

#include "tile_planes.h"

static size_t zl_bound(size_t n) {
    return (size_t)compressBound((uLong)n);
}

static size_t zl_compress(const void *src, size_t n, void *dst, size_t cap, void *work) {
    if (!tp_whole_tiles(n))
        return 0; /* not whole tiles of q16 values */
    tp_to_planes(src, n, work);
    uLongf out = (uLongf)cap;
    return compress2(dst, &out, work, (uLong)n, 1) == Z_OK ? (size_t)out : 0;
}

static int zl_inflate(const void *src, size_t len, void *dst, size_t n, void *work) {
    if (!tp_whole_tiles(n))
        return -1;
    uLongf out = (uLongf)n;
    if (uncompress(work, &out, src, (uLong)len) != Z_OK || out != (uLongf)n)
        return -1;
    tp_from_planes(work, n, dst);
    return 0;
}

const cov_tile_codec_t *cov_tile_codec_zlib(void) {
    static const cov_tile_codec_t codec = {"zlib-1-planes", zl_bound, zl_compress, zl_inflate};
    return &codec;
}
