/*
 * grid.h — the sparse tiled coverage grid.
 *
 * Cells are squares of cell_m metres in the local frame (frames.h). Cell
 * (ix, iy) covers x in [x0 + ix*cell, x0 + (ix+1)*cell) and likewise in y, with
 * (x0, y0) = (origin_x_m, origin_y_m) the grid's south-west corner. Its centre
 * is the point the coverage math evaluates.
 *
 * Cells are grouped in tiles of COV_TILE_SIDE x COV_TILE_SIDE. A tile's memory
 * is allocated the first time one of its cells is written; an unallocated tile
 * reads as "nothing seen" (M_k = 1), so untouched seabed costs no histogram
 * memory (only a 16-byte directory slot per tile).
 *
 * Tile memory layout (K = levels.k):
 *
 *   tile data = cell (0,0) | cell (1,0) | ... | cell (31,0) | cell (0,1) | ...
 *   cell      = [ q(w_1) ... q(w_K) ]            (hist.h)
 *   offset of level k of cell (cx, cy) = ((cy * COV_TILE_SIDE) + cx) * K + k
 *
 * Every change to a tile stamps it with the grid's next generation number, so
 * a publisher can send exactly the tiles changed since a generation.
 *
 * Grids may share a tile's memory (cov_grid_tile_share, cov_grid_assign,
 * cov_grid_clone): it is copied when one of them writes the tile, so sharing
 * never shows in values or stamps, only in memory.
 *
 * Cold tiles (optional, cold_codec in the config): cov_grid_cool keeps every
 * tile not written in the last cold_after_us of message time compressed in
 * memory; a read of a cold tile inflates it into a small LRU cache of
 * cold_cache_tiles tiles (per grid), a write makes it hot again. Values,
 * stamps and iteration are the same as without compression.
 *
 * Lifetime of a read pointer (cov_grid_tile, cov_grid_cell and the hook's
 * `old`): valid until the next call on g that is not const (a write, drop,
 * share, assign, cov_grid_cool, destroy) or on a grid sharing its tiles, and,
 * for a cold tile, until cold_cache_tiles other cold tiles of g have been
 * read. Without a codec a pointer lives until its tile is written or
 * dropped, as before. Hold one tile's pointer at a time per grid.
 *
 * A grid is not thread-safe: one writer, no concurrent readers (a read of a
 * cold tile changes the cache); grids that share tiles (a clone and its
 * source) belong to one thread.
 */
#ifndef LIBCOV_GRID_H
#define LIBCOV_GRID_H

#include <stddef.h>
#include <stdint.h>

#include "libcov/hist.h"
#include "libcov/status.h"
#include "libcov/tile_codec.h"

#ifdef __cplusplus
extern "C" {
#endif

#define COV_TILE_SIDE 32
#define COV_TILE_CELLS (COV_TILE_SIDE * COV_TILE_SIDE)
#define COV_GRID_MAX_CELLS_PER_SIDE (1 << 20) /* 524 km at 0.5 m */

typedef struct {
    double origin_x_m;    /* local x of the grid's south-west corner (m) */
    double origin_y_m;    /* local y of the grid's south-west corner (m) */
    double cell_m;        /* cell edge (m), > 0; default 0.5 */
    int32_t width_cells;  /* cells along x, 1 .. COV_GRID_MAX_CELLS_PER_SIDE */
    int32_t height_cells; /* cells along y, same range */
    cov_levels_t levels;  /* histogram levels (hist.h) */
    /* Cold tiles; all zero (the default): every tile stays inflated. Not part
     * of the geometry (cov_grid_assign etc. do not compare them); a clone
     * has its source's. */
    const cov_tile_codec_t *cold_codec; /* NULL: never compress; must outlive the grid */
    int64_t cold_after_us;    /* with a codec, > 0: a tile is cold after this long unwritten */
    int32_t cold_cache_tiles; /* with a codec: inflated cold tiles kept for reads, 1..65536
                                 (at least 2 are); 0: the longer side in tiles + 16 */
} cov_grid_config_t;

typedef struct cov_grid cov_grid_t;

/* Create an empty grid (no tile allocated). The config is validated and
 * copied. COV_OK, COV_EINVAL (names: non-finite origin, cell_m <= 0, extent out
 * of range, bad levels; with a cold_codec: a NULL function in it,
 * cold_after_us <= 0, cold_cache_tiles out of 0..65536), COV_ENOMEM. */
cov_status_t cov_grid_create(const cov_grid_config_t *cfg, cov_grid_t **out);
void cov_grid_destroy(cov_grid_t *g); /* NULL is a no-op */

/* Copy of src into a new grid (its tiles shared until written). */
cov_status_t cov_grid_clone(const cov_grid_t *src, cov_grid_t **out);
/* Make dst equal to src, values and stamps (same geometry and levels
 * required, else COV_EINVAL); dst then shares src's tiles until written.
 * COV_ENOMEM only if dst keeps no cold tiles and src has some (they are
 * inflated for dst; then dst is partly assigned). */
cov_status_t cov_grid_assign(cov_grid_t *dst, const cov_grid_t *src);
/* 1 if both grids have the same geometry, levels and cell values (an
 * unallocated tile equals an allocated all-ones tile). */
int cov_grid_equal(const cov_grid_t *a, const cov_grid_t *b);

const cov_grid_config_t *cov_grid_config(const cov_grid_t *g);
int cov_grid_levels_k(const cov_grid_t *g);
int32_t cov_grid_tiles_x(const cov_grid_t *g);
int32_t cov_grid_tiles_y(const cov_grid_t *g);

/* Cell index of a local point; COV_ERANGE if outside the grid. */
cov_status_t cov_grid_locate(const cov_grid_t *g, double x_m, double y_m, int32_t *ix, int32_t *iy);
/* Centre of a cell in the local frame (no range check). */
void cov_grid_cell_center(const cov_grid_t *g, int32_t ix, int32_t iy, double *x_m, double *y_m);

/* Read a cell: its K values, or NULL if its tile is unallocated (all ones) or
 * the index is out of range. A cold tile is read through the cache (lifetime
 * of the pointer: top of this file). */
const cov_q16_t *cov_grid_cell(const cov_grid_t *g, int32_t ix, int32_t iy);
/* Write access: allocates the tile if needed and stamps it changed. NULL on
 * out-of-range index or allocation failure (then nothing changed). */
cov_q16_t *cov_grid_cell_mut(cov_grid_t *g, int32_t ix, int32_t iy);

/* Allocate a tile without changing any value (its stamp is unchanged).
 * COV_OK, COV_ERANGE, COV_ENOMEM. */
cov_status_t cov_grid_tile_reserve(cov_grid_t *g, int32_t tx, int32_t ty);
/* A tile's data (layout above) or NULL if unallocated / out of range. A cold
 * tile is read through the cache (lifetime of the pointer: top of this file);
 * to test allocation only, cov_grid_tile_allocated costs no inflation. */
const cov_q16_t *cov_grid_tile(const cov_grid_t *g, int32_t tx, int32_t ty);
/* As cov_grid_tile, for a sweep that reads each tile once (the criteria, a
 * map file): a cold tile that is not in the cache is inflated into one buffer
 * kept for this, so it evicts no cached tile and the cache does not grow.
 * The pointer is valid until the next read of g (or the lifetime above). */
const cov_q16_t *cov_grid_tile_once(const cov_grid_t *g, int32_t tx, int32_t ty);
/* Mutable tile data, allocating it; stamps it changed. NULL on failure. */
cov_q16_t *cov_grid_tile_mut(cov_grid_t *g, int32_t tx, int32_t ty);
/* Overwrite a whole tile with COV_TILE_CELLS * K values; stamps it changed.
 * COV_OK, COV_EINVAL, COV_ERANGE, COV_ENOMEM (tile unchanged). */
cov_status_t cov_grid_tile_set(cov_grid_t *g, int32_t tx, int32_t ty, const cov_q16_t *data);
/* Overwrite a whole tile with the values whose compression by g's cold codec
 * is z[0 .. len) (0 < len < the tile's bytes), keeping it cold: a copy of z,
 * never inflated here. The caller vouches that z is what the codec's compress
 * gives for those values (e.g. it inflated and checked them): a tile that
 * does not inflate reads as all ones (nothing seen). Stamps it changed.
 * COV_OK, COV_EINVAL (no codec, bad len), COV_ERANGE, COV_ENOMEM (unchanged). */
cov_status_t cov_grid_tile_set_cold(cov_grid_t *g, int32_t tx, int32_t ty, const void *z,
                                    size_t len);
/* dst's tile (tx, ty) becomes src's, in values (same geometry and levels
 * required): as cov_grid_tile_set with src's tile when src holds it (stamped),
 * as cov_grid_tile_drop when not, but without a copy: the tile's memory is
 * shared until either grid writes it. COV_OK, COV_EINVAL, COV_ERANGE. */
cov_status_t cov_grid_tile_share(cov_grid_t *dst, const cov_grid_t *src, int32_t tx, int32_t ty);
/* 1 if a and b hold tile (tx, ty) in the same (shared) memory or both leave
 * it unallocated: then they are equal there, without a read (and without an
 * inflation). 0 otherwise, or on different geometry or out of range. */
int cov_grid_tile_same(const cov_grid_t *a, const cov_grid_t *b, int32_t tx, int32_t ty);
/* Number of tiles a and b hold in the same (shared) memory. */
size_t cov_grid_tiles_shared_with(const cov_grid_t *a, const cov_grid_t *b);
/* A hook called before every change of a tile (allocation included):
 * cov_grid_tile_reserve of an unallocated tile, cov_grid_tile_mut (and so
 * cov_grid_cell_mut, cov_grid_tile_set), cov_grid_tile_drop and
 * cov_grid_tile_restore; `old` is the tile as it is (NULL: unallocated, reads
 * as nothing seen). Not called by cov_grid_assign. One hook per grid; NULL
 * removes it. For an undo journal: keep the first `old` of each tile. */
typedef void (*cov_grid_write_hook_t)(void *ctx, int32_t tx, int32_t ty, const cov_q16_t *old);
void cov_grid_set_write_hook(cov_grid_t *g, cov_grid_write_hook_t hook, void *ctx);

/* Free a tile: it reads as "nothing seen" again. A change (stamped) if it was
 * allocated; nothing otherwise. COV_OK, COV_EINVAL, COV_ERANGE. */
cov_status_t cov_grid_tile_drop(cov_grid_t *g, int32_t tx, int32_t ty);
/* Restore a tile exactly as saved: its data and its stamp (the grid's
 * generation is raised to the stamp if below). For checkpoint loaders.
 * COV_OK, COV_EINVAL, COV_ERANGE, COV_ENOMEM (tile unchanged). */
cov_status_t cov_grid_tile_restore(cov_grid_t *g, int32_t tx, int32_t ty, const cov_q16_t *data,
                                   uint64_t stamp);
/* Generation stamp of a tile's last change (0: never changed). */
uint64_t cov_grid_tile_generation(const cov_grid_t *g, int32_t tx, int32_t ty);
/* The grid's generation: the largest stamp handed out so far. */
uint64_t cov_grid_generation(const cov_grid_t *g);
/* Set the generation counter (for a restored checkpoint); must not go down. */
cov_status_t cov_grid_set_generation(cov_grid_t *g, uint64_t generation);

/* Reader tokens: for a reader that keeps per-tile results and recomputes
 * only the tiles whose stamp changed (criteria_cache.h). Within one grid each
 * change takes a new, larger stamp, so an unchanged stamp means an unchanged
 * tile, as long as the grid is the one the results came from. The tokens say
 * so: a reader adds its own (any non-NULL address it owns) after a full
 * evaluation; a new grid (even one at a freed grid's address) has none, and
 * every call that sets stamps from outside the grid's counter
 * (cov_grid_assign into g, cov_grid_tile_restore) forgets them all. A grid
 * keeps COV_GRID_READERS tokens; a further one replaces the oldest, whose
 * reader then evaluates in full again. Bookkeeping, not a value (like the
 * read cache), so it may be added on a const grid. Cannot fail; g or token
 * NULL: no-op (and cov_grid_has_reader gives 0). */
#define COV_GRID_READERS 4
void cov_grid_add_reader(const cov_grid_t *g, const void *token);
int cov_grid_has_reader(const cov_grid_t *g, const void *token);

/* Iterate allocated tiles in row-major tile order: start with *cursor = 0;
 * returns 1 and the tile's (tx, ty) while there is one, then 0. */
int cov_grid_next_tile(const cov_grid_t *g, size_t *cursor, int32_t *tx, int32_t *ty);

size_t cov_grid_tiles_allocated(const cov_grid_t *g);
/* 1 if tile (tx, ty) is allocated, 0 if not or out of range (never inflates). */
int cov_grid_tile_allocated(const cov_grid_t *g, int32_t tx, int32_t ty);

/* Advance the grid's message clock to now_utime (us; writes from here on are
 * dated now_utime) and compress every hot tile not written since
 * now_utime - cold_after_us (a tile it shares with other grids is compressed
 * for them too). *cooled (NULL allowed): tiles compressed by this call. A
 * tile that does not shrink stays hot, dated now_utime. Without a codec:
 * COV_OK, nothing done. COV_OK, COV_EINVAL (g NULL, now_utime before the
 * clock), COV_ENOMEM (the tiles compressed so far stay so; the rest hot). */
cov_status_t cov_grid_cool(cov_grid_t *g, int64_t now_utime, size_t *cooled);
/* Tiles of g held compressed now. */
size_t cov_grid_tiles_cold(const cov_grid_t *g);
/* Reads of a cold tile that missed the cache (each one inflation). */
uint64_t cov_grid_cold_inflations(const cov_grid_t *g);
/* Heap bytes held by the grid (directory + tiles, a cold tile counting its
 * compressed bytes, + the read cache; a shared tile counts in full in each
 * grid that holds it). */
size_t cov_grid_memory_bytes(const cov_grid_t *g);
/* Heap bytes the n grids (same geometry and levels, else 0) hold together,
 * a tile buffer they share counted once. */
size_t cov_grid_memory_bytes_of(const cov_grid_t *const *grids, size_t n);
/* Bytes of one tile's histogram data. */
size_t cov_grid_tile_bytes(const cov_grid_t *g);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_GRID_H */
