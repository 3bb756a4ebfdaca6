/*
 * tile_zstd.h — zstd (level 1) as the codec of a grid's cold tiles
 * (tile_codec.h), of the byte planes that cov_tile_codec_zlib() deflates.
 * Part of cov::io, which links libzstd.
 *
 * On the 2 km survey's maps it keeps tiles smaller than the zlib codec
 * (5.05x against 4.72x on the estimated map) and compresses and inflates them
 * about 3.5x faster (docs/cold-tiles.md), so that reads of cold tiles (the
 * planner's, the criteria's) cost less.
 */
#ifndef LIBCOV_TILE_ZSTD_H
#define LIBCOV_TILE_ZSTD_H

#include "libcov/tile_codec.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The codec: a static table that lives as long as the program. Thread-safe:
 * each thread has its own zstd contexts, made at its first compress or
 * inflate and freed when it exits (the one allocation an inflate can make:
 * if it fails, the inflate fails, and the grid reads the tile as nothing
 * seen, never as more). */
const cov_tile_codec_t *cov_tile_codec_zstd(void);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_TILE_ZSTD_H */
