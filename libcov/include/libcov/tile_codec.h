/*
 * tile_codec.h — how a grid keeps its cold tiles compressed in memory.
 *
 * libcov itself links no compressor (libc and libm only): a grid that keeps
 * cold tiles compressed is given a codec in its config (grid.h,
 * cov_grid_config_t.cold_codec). cov::io provides zlib's (tile_zlib.h,
 * cov_tile_codec_zlib()); another codec is another table of these three
 * functions. The bytes never leave the process, so the codec needs no
 * versioned format.
 */
#ifndef LIBCOV_TILE_CODEC_H
#define LIBCOV_TILE_CODEC_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const char *name; /* for messages, e.g. "zlib-1" */
    /* Largest compressed size of n input bytes (cannot fail). */
    size_t (*bound)(size_t n);
    /* Compress n bytes of src into dst (cap bytes), with n bytes of work
     * space the caller owns; the compressed size, or 0 if it failed or did
     * not fit. */
    size_t (*compress)(const void *src, size_t n, void *dst, size_t cap, void *work);
    /* Inflate len bytes of src into exactly n bytes of dst, with n bytes of
     * work space; 0 on success, -1 if the input is not a compressed block of
     * n bytes. Must not allocate: a grid's read of a cold tile cannot fail. */
    int (*inflate)(const void *src, size_t len, void *dst, size_t n, void *work);
} cov_tile_codec_t;

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_TILE_CODEC_H */
