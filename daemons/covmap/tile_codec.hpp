// tile_codec.hpp - the COVERAGE_TILE payload: n_values uint16 histogram
// values as little-endian bytes, zlib-compressed when that is smaller (a tile
// of untouched or saturated cells shrinks from 32 KiB to a few hundred bytes).
// Also the COVERAGE_STATUS tile table (per-tile versions, for the mirror's
// per-tile repair) and the array-length pre-checks of the two types whose
// arrays lcm_convert.hpp does not know (coverage_status_t, coverage_resync_t).
// Deterministic: the same values always give the same bytes.
#ifndef COV_COVMAP_TILE_CODEC_HPP
#define COV_COVMAP_TILE_CODEC_HPP

#include <cstdint>
#include <string>
#include <vector>

#include "cov/coverage_resync_t.hpp"
#include "cov/coverage_status_t.hpp"
#include "cov/coverage_tile_t.hpp"
#include "libcov/hist.h"

namespace cov {

/// Fill t.n_values, t.encoding, t.n_bytes, t.data from n values.
void encode_tile_values(const cov_q16_t* values, size_t n, coverage_tile_t* t);
/// Decode t's payload into out (exactly t.n_values values). false and *err
/// on a bad encoding, a size mismatch or a corrupt zlib stream.
bool decode_tile_values(const coverage_tile_t& t, std::vector<cov_q16_t>* out, std::string* err);

/// One entry of the status tile table.
struct TileVersion {
    int32_t tx = 0, ty = 0;
    int64_t version = 0;  ///< >= 1
};

/// Fill s.tiles_x, s.tiles_y, s.table_tiles, s.table_encoding, s.n_table_bytes,
/// s.table from `entries` (any order; sorted here into column-major order).
void encode_tile_table(int32_t tiles_x, int32_t tiles_y, std::vector<TileVersion> entries,
                       coverage_status_t* s);
/// Decode s's table into `out` (column-major order). false and *err on a bad
/// encoding, a corrupt stream, an entry outside tiles_x x tiles_y, a version
/// < 1 or above s.publication, or a count that differs from s.table_tiles.
bool decode_tile_table(const coverage_status_t& s, std::vector<TileVersion>* out, std::string* err);


}  // namespace cov

#endif
