// tile_codec.cpp - see tile_codec.hpp.
#include "tile_codec.hpp"

#include <zlib.h>

namespace cov {

void encode_tile_values(const cov_q16_t* v, size_t n, coverage_tile_t* t)
{
    std::vector<uint8_t> raw(2 * n);
    for (size_t i = 0; i < n; i++) {
        raw[2 * i] = static_cast<uint8_t>(v[i] & 0xFFu);
        raw[2 * i + 1] = static_cast<uint8_t>(v[i] >> 8);
    }
    t->n_values = static_cast<int32_t>(n);
    uLongf cap = compressBound(static_cast<uLong>(raw.size()));
    std::vector<uint8_t> z(cap);
    if (compress2(z.data(), &cap, raw.data(), static_cast<uLong>(raw.size()), 1) == Z_OK &&
        cap < raw.size()) {
        z.resize(cap);
        t->encoding = coverage_tile_t::ENCODING_ZLIB_LE16;
        t->data = std::move(z);
    } else {
        t->encoding = coverage_tile_t::ENCODING_RAW_LE16;
        t->data = std::move(raw);
    }
    t->n_bytes = static_cast<int32_t>(t->data.size());
}

bool decode_tile_values(const coverage_tile_t& t, std::vector<cov_q16_t>* out, std::string* err)
{
    if (t.n_values < 0 || t.n_values > (1 << 22) || t.n_bytes < 0 ||
        static_cast<size_t>(t.n_bytes) != t.data.size()) {
        if (err) *err = "tile payload sizes inconsistent";
        return false;
    }
    const size_t n = static_cast<size_t>(t.n_values);
    std::vector<uint8_t> raw;
    if (t.encoding == coverage_tile_t::ENCODING_RAW_LE16) {
        if (t.data.size() != 2 * n) {
            if (err) *err = "raw tile payload has " + std::to_string(t.data.size()) + " bytes, want " +
                            std::to_string(2 * n);
            return false;
        }
        raw = t.data;
    } else if (t.encoding == coverage_tile_t::ENCODING_ZLIB_LE16) {
        raw.resize(2 * n);
        uLongf len = static_cast<uLongf>(raw.size());
        if (uncompress(raw.data(), &len, t.data.data(), static_cast<uLong>(t.data.size())) != Z_OK ||
            len != raw.size()) {
            if (err) *err = "zlib tile payload corrupt or of the wrong size";
            return false;
        }
    } else {
        if (err) *err = "unknown tile encoding " + std::to_string(t.encoding);
        return false;
    }
    out->resize(n);
    for (size_t i = 0; i < n; i++)
        (*out)[i] = static_cast<cov_q16_t>(raw[2 * i] | (raw[2 * i + 1] << 8));
    return true;
}

}  // namespace cov
