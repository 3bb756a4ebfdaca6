// tile_codec.hpp - the COVERAGE_TILE payload: n_values uint16 histogram
// values as little-endian bytes, zstd-compressed (payload format 2) when that
// is smaller (a tile of untouched or saturated cells shrinks from 32 KiB to a
// few dozen bytes). Tiles of format 1 (zlib) are still read; see
// coverage_tile_t.lcm and docs/tile-codec.md.
// Also the COVERAGE_STATUS tile table (per-tile versions, for the mirror's
// per-tile repair), the grid geometry a tile carries (shared by the mirror and
// covrender) and the largest map any of them accepts. The array-length
// pre-checks of these types are cov::lcm_arrays_fit in cov/wire/lcm_convert.hpp.
// Deterministic: the same values always give the same bytes.
#ifndef COV_WIRE_TILE_CODEC_HPP
#define COV_WIRE_TILE_CODEC_HPP

#include <cstdint>
#include <string>
#include <vector>

#include "cov/coverage_resync_t.hpp"
#include "cov/coverage_status_t.hpp"
#include "cov/coverage_tile_t.hpp"
#include "libcov/grid.h"
#include "libcov/hist.h"

namespace cov {

/// The largest map, in tiles (tiles_x * tiles_y), that covmap builds and that a
/// subscriber sizes itself for: 2^20 tiles = 1.07e9 cells, e.g. 16.7 km x
/// 16.7 km at 0.5 m. The grid's own limit (2^20 cells a side) is 1024 times
/// that; a subscriber's directory and per-tile state (~50 bytes a tile) for it
/// would be 50 GB, so one garbage COVERAGE_TILE or COVERAGE_STATUS claiming such
/// a geometry would exhaust memory (reproducer: test/fuzz/
/// regress/lcm_handlers/status-huge-tile-grid.bin). Anything larger is refused
/// before a byte is allocated.
constexpr int64_t kMaxMapTiles = int64_t{1} << 20;

/// Tiles of a grid of width x height cells (each side rounded up to tiles).
inline int64_t map_tiles(int64_t width_cells, int64_t height_cells) {
    return ((width_cells + COV_TILE_SIDE - 1) / COV_TILE_SIDE) *
           ((height_cells + COV_TILE_SIDE - 1) / COV_TILE_SIDE);
}

/// The grid geometry a tile carries (origin, cell, extent, levels). false and
/// *err when it is not a valid grid (cov_grid_create's checks, n_values !=
/// cells * k) or larger than kMaxMapTiles.
bool grid_config_from_tile(const coverage_tile_t &t, cov_grid_config_t *gc, std::string *err);
/// Whether two grid geometries are the same (origin, cell, extent and every level).
bool same_grid_geometry(const cov_grid_config_t &a, const cov_grid_config_t &b);

/// The oldest payload format this build reads (1: raw or zlib).
constexpr int8_t kOldestFormatVersion = 1;

/// Fill t.format_version (FORMAT_VERSION), t.n_values, t.encoding (zstd, or raw
/// when zstd is not smaller), t.n_bytes, t.data from n values. Deterministic
/// for one libzstd version. Cannot fail.
void encode_tile_values(const cov_q16_t *values, size_t n, coverage_tile_t *t);
/// Whether this build reads t's payload format (kOldestFormatVersion <=
/// t.format_version <= coverage_tile_t::FORMAT_VERSION). false and *err
/// ("tile (3, 4) format_version 3, this build reads 1 and 2") otherwise; err
/// may be NULL.
bool tile_format_supported(const coverage_tile_t &t, std::string *err);
/// tile_format_supported() and t.encoding is one its format defines (raw, or
/// zlib in format 1, zstd in format 2). false and *err ("tile (3, 4)
/// format_version 2: encoding 1 (zlib) is not one of that format's (0 raw, 2
/// zstd)") otherwise; err may be NULL.
bool tile_encoding_supported(const coverage_tile_t &t, std::string *err);
/// Decode t's payload into out (exactly t.n_values values). false and *err
/// on a format version or encoding tile_encoding_supported() refuses, a size
/// mismatch or a corrupt zlib or zstd payload (then out's content is
/// unspecified).
bool decode_tile_values(const coverage_tile_t &t, std::vector<cov_q16_t> *out, std::string *err);

/// One entry of the status tile table.
struct TileVersion {
    int32_t tx = 0, ty = 0;
    int64_t version = 0; ///< >= 1
};

/// Fill s.tiles_x, s.tiles_y, s.table_tiles, s.table_encoding, s.n_table_bytes,
/// s.table from `entries` (any order; sorted here into column-major order).
void encode_tile_table(int32_t tiles_x, int32_t tiles_y, std::vector<TileVersion> entries,
                       coverage_status_t *s);
/// Decode s's table into `out` (column-major order). false and *err on a bad
/// encoding, a corrupt stream, an entry outside tiles_x x tiles_y, a version
/// < 1 or above s.publication, or a count that differs from s.table_tiles.
bool decode_tile_table(const coverage_status_t &s, std::vector<TileVersion> *out, std::string *err);

} // namespace cov

#endif
