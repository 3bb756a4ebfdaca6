// tile_codec.hpp - the COVERAGE_TILE payload: n_values uint16 histogram
// values as little-endian bytes, zlib-compressed when that is smaller (a tile
// of untouched or saturated cells shrinks from 32 KiB to a few hundred bytes).
// Deterministic: the same values always give the same bytes.
#ifndef COV_COVMAP_TILE_CODEC_HPP
#define COV_COVMAP_TILE_CODEC_HPP

#include <string>
#include <vector>

#include "cov/coverage_tile_t.hpp"
#include "libcov/hist.h"

namespace cov {

/// Fill t.n_values, t.encoding, t.n_bytes, t.data from n values.
void encode_tile_values(const cov_q16_t* values, size_t n, coverage_tile_t* t);
/// Decode t's payload into out (exactly t.n_values values). false and *err
/// on a bad encoding, a size mismatch or a corrupt zlib stream.
bool decode_tile_values(const coverage_tile_t& t, std::vector<cov_q16_t>* out, std::string* err);

}  // namespace cov

#endif
