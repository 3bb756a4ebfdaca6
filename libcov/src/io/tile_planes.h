/*
 * tile_planes.h — the byte layout the cold-tile codecs compress (internal to
 * cov::io; tile_zlib.c, tile_zstd.c).
 *
 * A tile's values are reordered so that the compressor sees long runs of
 * similar bytes:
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
#ifndef LIBCOV_IO_TILE_PLANES_H
#define LIBCOV_IO_TILE_PLANES_H

#include <stddef.h>
#include <stdint.h>

#include "libcov/grid.h"

#define TP_CELLS ((size_t)COV_TILE_CELLS)

/* Whether n bytes are whole tiles of q16 values (what the layout needs). */
static inline int tp_whole_tiles(size_t n) {
    return n > 0 && n % (2 * TP_CELLS) == 0;
}

/* The byte planes of n bytes of values into out (n bytes). */
static inline void tp_to_planes(const uint16_t *v, size_t n, uint8_t *out) {
    const size_t vals = n / 2, K = vals / TP_CELLS;
    for (size_t k = 0; k < K; k++) {
        uint16_t prev = 0;
        for (size_t c = 0; c < TP_CELLS; c++) {
            const uint16_t x = v[c * K + k];
            const uint16_t d = (uint16_t)(x - prev);
            prev = x;
            out[k * TP_CELLS + c] = (uint8_t)(d >> 8);
            out[vals + k * TP_CELLS + c] = (uint8_t)(d & 0xFFu);
        }
    }
}

/* The values of n bytes of byte planes into v. */
static inline void tp_from_planes(const uint8_t *in, size_t n, uint16_t *v) {
    const size_t vals = n / 2, K = vals / TP_CELLS;
    for (size_t k = 0; k < K; k++) {
        uint16_t prev = 0;
        for (size_t c = 0; c < TP_CELLS; c++) {
            const uint16_t d =
                (uint16_t)((unsigned)in[k * TP_CELLS + c] << 8 | in[vals + k * TP_CELLS + c]);
            prev = (uint16_t)(prev + d);
            v[c * K + k] = prev;
        }
    }
}

#endif /* LIBCOV_IO_TILE_PLANES_H */
