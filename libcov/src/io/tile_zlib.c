/*
 * tile_zlib.c — zlib level 1 for cold tiles (tile_zlib.h).
 *
 * Before deflate, a tile's values are reordered so that deflate sees long
 * runs of similar bytes:
 *
 *   values (grid.h)   v[c * K + k]       cell c = 0..1023, level k = 0..K-1
 *   level planes      d[k * 1024 + c] = v[c * K + k] - v[(c - 1) * K + k]
 *                     (mod 2^16; v[-1] = 0): neighbouring cells are alike
 *   byte planes       the 2 * 1024 * K high bytes of d, then the low bytes
 *
 * On the 2 km survey's estimated map this is 4.8x against 2.5x for deflate
 * of the values as they are (same level 1). The bytes never leave the
 * process, so the layout carries no version.
 */
#include "libcov/tile_zlib.h"

#include <stdint.h>
#include <zlib.h>

#include "libcov/grid.h"

#define CELLS ((size_t)COV_TILE_CELLS)

static size_t zl_bound(size_t n) {
    return (size_t)compressBound((uLong)n);
}

/* The byte planes of n bytes of values (n a multiple of 2 * CELLS) into out. */
static void to_planes(const uint16_t *v, size_t n, uint8_t *out) {
    const size_t vals = n / 2, K = vals / CELLS;
    for (size_t k = 0; k < K; k++) {
        uint16_t prev = 0;
        for (size_t c = 0; c < CELLS; c++) {
            const uint16_t x = v[c * K + k];
            const uint16_t d = (uint16_t)(x - prev);
            prev = x;
            out[k * CELLS + c] = (uint8_t)(d >> 8);
            out[vals + k * CELLS + c] = (uint8_t)(d & 0xFFu);
        }
    }
}

static void from_planes(const uint8_t *in, size_t n, uint16_t *v) {
    const size_t vals = n / 2, K = vals / CELLS;
    for (size_t k = 0; k < K; k++) {
        uint16_t prev = 0;
        for (size_t c = 0; c < CELLS; c++) {
            const uint16_t d =
                (uint16_t)((unsigned)in[k * CELLS + c] << 8 | in[vals + k * CELLS + c]);
            prev = (uint16_t)(prev + d);
            v[c * K + k] = prev;
        }
    }
}

static size_t zl_compress(const void *src, size_t n, void *dst, size_t cap, void *work) {
    if (n == 0 || n % (2 * CELLS) != 0)
        return 0; /* not whole tiles of q16 values */
    to_planes(src, n, work);
    uLongf out = (uLongf)cap;
    return compress2(dst, &out, work, (uLong)n, 1) == Z_OK ? (size_t)out : 0;
}

static int zl_inflate(const void *src, size_t len, void *dst, size_t n, void *work) {
    if (n == 0 || n % (2 * CELLS) != 0)
        return -1;
    uLongf out = (uLongf)n;
    if (uncompress(work, &out, src, (uLong)len) != Z_OK || out != (uLongf)n)
        return -1;
    from_planes(work, n, dst);
    return 0;
}

const cov_tile_codec_t *cov_tile_codec_zlib(void) {
    static const cov_tile_codec_t codec = {"zlib-1-planes", zl_bound, zl_compress, zl_inflate};
    return &codec;
}
