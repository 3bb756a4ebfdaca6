/*
 * tile_zlib.h — zlib (level 1) as the codec of a grid's cold tiles
 * (tile_codec.h). Part of cov::io, which links zlib.
 */
#ifndef LIBCOV_TILE_ZLIB_H
#define LIBCOV_TILE_ZLIB_H

#include "libcov/tile_codec.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The codec: a static table that lives as long as the program. Cannot fail;
 * thread-safe (each call uses its own zlib stream). */
const cov_tile_codec_t *cov_tile_codec_zlib(void);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_TILE_ZLIB_H */
