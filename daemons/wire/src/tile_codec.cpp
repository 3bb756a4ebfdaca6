// tile_codec.cpp - see tile_codec.hpp.
#include "cov/wire/tile_codec.hpp"

#include <cmath>

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <memory>

namespace cov {

namespace {

// zstd level 1: on a seed-1 mission's 17,090 tiles, 1.27x zlib-1's ratio, 3.2-3.5x its
// compress and 3.9-4.4x its inflate speed (docs/tile-codec.md).
constexpr int kZstdLevel = 1;

// One compression and one decompression context per thread, reused: with a
// fresh context per tile (ZSTD_compress), bench_codec's wire encode ran 1.8x
// slower. They carry no state from one tile to the next (each tile is one
// whole frame), so the bytes do not depend on what the thread encoded before.
ZSTD_CCtx *zstd_cctx() {
    thread_local std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)> c{ZSTD_createCCtx(),
                                                                        ZSTD_freeCCtx};
    return c.get();
}
ZSTD_DCtx *zstd_dctx() {
    thread_local std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> d{ZSTD_createDCtx(),
                                                                        ZSTD_freeDCtx};
    return d.get();
}

std::string tile_name(const coverage_tile_t &t) {
    return "tile (" + std::to_string(t.tx) + ", " + std::to_string(t.ty) + ")";
}

const char *encoding_name(int encoding) {
    switch (encoding) {
    case coverage_tile_t::ENCODING_RAW_LE16:
        return "raw";
    case coverage_tile_t::ENCODING_ZLIB_LE16:
        return "zlib";
    case coverage_tile_t::ENCODING_ZSTD_LE16:
        return "zstd";
    default:
        return "unknown";
    }
}

// The compressed encoding a format defines (besides raw): zlib in 1, zstd in 2.
int8_t compressed_encoding(int format_version) {
    return format_version == 1 ? coverage_tile_t::ENCODING_ZLIB_LE16
                               : coverage_tile_t::ENCODING_ZSTD_LE16;
}

bool inflate_zlib(const std::vector<uint8_t> &in, uint8_t *raw, size_t size) {
    uLongf len = static_cast<uLongf>(size);
    return uncompress(raw, &len, in.data(), static_cast<uLong>(in.size())) == Z_OK && len == size;
}

// Exactly size bytes, as the frame header says: a frame claiming another size
// is refused before anything is inflated.
bool inflate_zstd(const std::vector<uint8_t> &in, uint8_t *raw, size_t size) {
    if (ZSTD_getFrameContentSize(in.data(), in.size()) != size)
        return false;
    ZSTD_DCtx *d = zstd_dctx();
    return d && ZSTD_decompressDCtx(d, raw, size, in.data(), in.size()) == size;
}

// The wire's values are little-endian 16-bit; on a host that stores a
// cov_q16_t so, values and payload bytes convert by a copy (the compiler folds
// this test), elsewhere byte by byte.
bool host_is_le16() {
    const uint16_t one = 1;
    uint8_t first = 0;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

void values_to_le16(const cov_q16_t *v, size_t n, uint8_t *raw) {
    if (host_is_le16()) {
        std::memcpy(raw, v, 2 * n);
        return;
    }
    for (size_t i = 0; i < n; i++) {
        raw[2 * i] = static_cast<uint8_t>(v[i] & 0xFFu);
        raw[2 * i + 1] = static_cast<uint8_t>(v[i] >> 8);
    }
}

// In place: raw holds n little-endian values where v is (the same memory).
void le16_to_values(cov_q16_t *v, size_t n) {
    if (host_is_le16())
        return;
    const uint8_t *raw = reinterpret_cast<const uint8_t *>(v);
    for (size_t i = 0; i < n; i++) {
        uint8_t lo = raw[2 * i], hi = raw[2 * i + 1];
        v[i] = static_cast<cov_q16_t>(lo | (hi << 8));
    }
}

} // namespace

void encode_tile_values(const cov_q16_t *v, size_t n, coverage_tile_t *t) {
    std::vector<uint8_t> raw(2 * n);
    values_to_le16(v, n, raw.data());
    t->format_version = coverage_tile_t::FORMAT_VERSION;
    t->n_values = static_cast<int32_t>(n);
    std::vector<uint8_t> z(ZSTD_compressBound(raw.size()));
    ZSTD_CCtx *c = zstd_cctx();
    const size_t len =
        c ? ZSTD_compressCCtx(c, z.data(), z.size(), raw.data(), raw.size(), kZstdLevel)
          : ZSTD_compress(z.data(), z.size(), raw.data(), raw.size(), kZstdLevel);
    if (!ZSTD_isError(len) && len < raw.size()) {
        z.resize(len);
        t->encoding = coverage_tile_t::ENCODING_ZSTD_LE16;
        t->data = std::move(z);
    } else {
        t->encoding = coverage_tile_t::ENCODING_RAW_LE16;
        t->data = std::move(raw);
    }
    t->n_bytes = static_cast<int32_t>(t->data.size());
}

bool tile_format_supported(const coverage_tile_t &t, std::string *err) {
    if (t.format_version >= kOldestFormatVersion &&
        t.format_version <= coverage_tile_t::FORMAT_VERSION)
        return true;
    if (err)
        *err = tile_name(t) + " format_version " + std::to_string(t.format_version) +
               ", this build reads " + std::to_string(kOldestFormatVersion) + " and " +
               std::to_string(coverage_tile_t::FORMAT_VERSION);
    return false;
}

bool tile_encoding_supported(const coverage_tile_t &t, std::string *err) {
    if (!tile_format_supported(t, err))
        return false;
    const int8_t z = compressed_encoding(t.format_version);
    if (t.encoding == coverage_tile_t::ENCODING_RAW_LE16 || t.encoding == z)
        return true;
    if (err)
        *err = tile_name(t) + " format_version " + std::to_string(t.format_version) +
               ": encoding " + std::to_string(t.encoding) + " (" + encoding_name(t.encoding) +
               ") is not one of that format's (0 raw, " + std::to_string(z) + " " +
               encoding_name(z) + ")";
    return false;
}

bool decode_tile_values(const coverage_tile_t &t, std::vector<cov_q16_t> *out, std::string *err) {
    if (!tile_encoding_supported(t, err))
        return false;
    if (t.n_values < 0 || t.n_values > (1 << 22) || t.n_bytes < 0 ||
        static_cast<size_t>(t.n_bytes) != t.data.size()) {
        if (err)
            *err = tile_name(t) + ": payload sizes inconsistent (n_values " +
                   std::to_string(t.n_values) + ", n_bytes " + std::to_string(t.n_bytes) + ")";
        return false;
    }
    const size_t n = static_cast<size_t>(t.n_values);
    if (t.encoding == coverage_tile_t::ENCODING_RAW_LE16 && t.data.size() != 2 * n) {
        if (err)
            *err = "raw tile payload has " + std::to_string(t.data.size()) + " bytes, want " +
                   std::to_string(2 * n);
        return false;
    }
    // inflated straight into out (a mirror reuses its buffer: no allocation per tile)
    out->resize(n);
    uint8_t *raw = reinterpret_cast<uint8_t *>(out->data());
    if (t.encoding == coverage_tile_t::ENCODING_RAW_LE16) {
        if (n > 0)
            std::memcpy(raw, t.data.data(), 2 * n);
    } else {
        const bool zlib = t.encoding == coverage_tile_t::ENCODING_ZLIB_LE16;
        if (!(zlib ? inflate_zlib(t.data, raw, 2 * n) : inflate_zstd(t.data, raw, 2 * n))) {
            if (err)
                *err = tile_name(t) + ": " + encoding_name(t.encoding) +
                       " payload corrupt or not of " + std::to_string(2 * n) + " bytes";
            return false;
        }
    }
    le16_to_values(out->data(), n);
    return true;
}

// ---- the status tile table ------------------------------------------------

namespace {

void put_varint(std::vector<uint8_t> *b, uint64_t v) {
    while (v >= 0x80) {
        b->push_back(static_cast<uint8_t>(v | 0x80));
        v >>= 7;
    }
    b->push_back(static_cast<uint8_t>(v));
}

bool get_varint(const std::vector<uint8_t> &b, size_t *pos, uint64_t *v) {
    uint64_t x = 0;
    for (int shift = 0; shift < 64; shift += 7) {
        if (*pos >= b.size())
            return false;
        const uint8_t c = b[(*pos)++];
        x |= static_cast<uint64_t>(c & 0x7f) << shift;
        if (!(c & 0x80)) {
            *v = x;
            return true;
        }
    }
    return false; // more than 10 bytes
}

uint64_t zigzag(int64_t v) {
    return (static_cast<uint64_t>(v) << 1) ^ static_cast<uint64_t>(v >> 63);
}
int64_t unzigzag(uint64_t u) {
    return static_cast<int64_t>(u >> 1) ^ -static_cast<int64_t>(u & 1);
}

} // namespace

void encode_tile_table(int32_t tiles_x, int32_t tiles_y, std::vector<TileVersion> e,
                       coverage_status_t *s) {
    std::sort(e.begin(), e.end(), [](const TileVersion &a, const TileVersion &b) {
        return a.tx != b.tx ? a.tx < b.tx : a.ty < b.ty;
    });
    std::vector<uint8_t> raw;
    raw.reserve(2 * e.size() + 16);
    int64_t prev_ord = -1, prev_v = 0;
    for (const TileVersion &t : e) {
        const int64_t ord = static_cast<int64_t>(t.tx) * tiles_y + t.ty;
        put_varint(&raw, static_cast<uint64_t>(ord - prev_ord - 1));
        put_varint(&raw, zigzag(t.version - prev_v));
        prev_ord = ord;
        prev_v = t.version;
    }
    s->tiles_x = tiles_x;
    s->tiles_y = tiles_y;
    s->table_tiles = static_cast<int32_t>(e.size());
    uLongf cap = compressBound(static_cast<uLong>(raw.size()));
    std::vector<uint8_t> z(cap);
    if (!raw.empty() &&
        compress2(z.data(), &cap, raw.data(), static_cast<uLong>(raw.size()), 6) == Z_OK &&
        cap < raw.size()) {
        z.resize(cap);
        s->table_encoding = coverage_status_t::TABLE_ZLIB_VARINT;
        s->table = std::move(z);
    } else {
        s->table_encoding = coverage_status_t::TABLE_VARINT;
        s->table = std::move(raw);
    }
    s->n_table_bytes = static_cast<int32_t>(s->table.size());
}

bool grid_config_from_tile(const coverage_tile_t &t, cov_grid_config_t *gc, std::string *err) {
    auto fail = [err](const std::string &why) {
        if (err)
            *err = why;
        return false;
    };
    cov_grid_config_t c{};
    c.origin_x_m = t.origin_x_m;
    c.origin_y_m = t.origin_y_m;
    c.cell_m = t.cell_m;
    c.width_cells = t.width_cells;
    c.height_cells = t.height_cells;
    if (t.k < COV_K_MIN || t.k > COV_K_MAX || static_cast<size_t>(t.k) != t.levels.size() ||
        cov_levels_make(t.k, t.levels.data(), &c.levels) != COV_OK)
        return fail("tile: k " + std::to_string(t.k) + " or its levels invalid");
    if (t.n_values != COV_TILE_CELLS * t.k)
        return fail("tile: n_values " + std::to_string(t.n_values) + " is not cells * k");
    if (!std::isfinite(t.origin_x_m) || !std::isfinite(t.origin_y_m) || !std::isfinite(t.cell_m) ||
        !(t.cell_m > 0) || t.width_cells < 1 || t.height_cells < 1)
        return fail("tile: grid origin, cell_m or extent invalid");
    const int64_t n = map_tiles(t.width_cells, t.height_cells);
    if (n > kMaxMapTiles)
        return fail("tile: grid of " + std::to_string(t.width_cells) + " x " +
                    std::to_string(t.height_cells) + " cells = " + std::to_string(n) +
                    " tiles, more than " + std::to_string(kMaxMapTiles));
    *gc = c;
    return true;
}

bool same_grid_geometry(const cov_grid_config_t &a, const cov_grid_config_t &b) {
    if (a.origin_x_m != b.origin_x_m || a.origin_y_m != b.origin_y_m || a.cell_m != b.cell_m ||
        a.width_cells != b.width_cells || a.height_cells != b.height_cells ||
        a.levels.k != b.levels.k)
        return false;
    for (int k = 0; k < a.levels.k; k++)
        if (a.levels.w[k] != b.levels.w[k])
            return false;
    return true;
}

bool decode_tile_table(const coverage_status_t &s, std::vector<TileVersion> *out,
                       std::string *err) {
    auto fail = [err](const std::string &why) {
        if (err)
            *err = why;
        return false;
    };
    out->clear();
    if (s.tiles_x < 0 || s.tiles_y < 0 || s.tiles_x > (1 << 15) || s.tiles_y > (1 << 15))
        return fail("tile table: tiles_x or tiles_y out of range");
    const int64_t n_tiles = static_cast<int64_t>(s.tiles_x) * s.tiles_y;
    if (n_tiles > kMaxMapTiles)
        return fail("tile table: " + std::to_string(s.tiles_x) + " x " + std::to_string(s.tiles_y) +
                    " tiles, more than " + std::to_string(kMaxMapTiles));
    if (s.table_tiles < 0 || s.table_tiles > n_tiles)
        return fail("tile table: " + std::to_string(s.table_tiles) + " entries for " +
                    std::to_string(n_tiles) + " tiles");
    if (s.n_table_bytes < 0 || static_cast<size_t>(s.n_table_bytes) != s.table.size())
        return fail("tile table: n_table_bytes does not match the table");
    std::vector<uint8_t> raw;
    if (s.table_encoding == coverage_status_t::TABLE_VARINT) {
        raw = s.table;
    } else if (s.table_encoding == coverage_status_t::TABLE_ZLIB_VARINT) {
        // at most 2 varints of 10 bytes per entry
        const size_t cap = 20 * static_cast<size_t>(s.table_tiles) + 16;
        raw.resize(cap);
        uLongf len = static_cast<uLongf>(cap);
        const int rc =
            uncompress(raw.data(), &len, s.table.data(), static_cast<uLong>(s.table.size()));
        if (rc != Z_OK)
            return fail("tile table: zlib stream corrupt or too long");
        raw.resize(len);
    } else {
        return fail("tile table: unknown encoding " + std::to_string(s.table_encoding));
    }
    out->reserve(static_cast<size_t>(s.table_tiles));
    size_t pos = 0;
    int64_t prev_ord = -1, prev_v = 0;
    while (pos < raw.size()) {
        uint64_t gap = 0, dv = 0;
        if (!get_varint(raw, &pos, &gap) || !get_varint(raw, &pos, &dv))
            return fail("tile table: truncated entry");
        if (gap >= static_cast<uint64_t>(n_tiles))
            return fail("tile table: entry beyond the grid");
        const int64_t ord = prev_ord + 1 + static_cast<int64_t>(gap);
        const int64_t v = prev_v + unzigzag(dv);
        if (ord >= n_tiles)
            return fail("tile table: entry beyond the grid");
        if (v < 1 || v > s.publication)
            return fail("tile table: version " + std::to_string(v) + " outside 1.." +
                        std::to_string(s.publication));
        if (out->size() >= static_cast<size_t>(s.table_tiles))
            return fail("tile table: more entries than table_tiles");
        TileVersion t;
        t.tx = static_cast<int32_t>(ord / s.tiles_y);
        t.ty = static_cast<int32_t>(ord % s.tiles_y);
        t.version = v;
        out->push_back(t);
        prev_ord = ord;
        prev_v = v;
    }
    if (out->size() != static_cast<size_t>(s.table_tiles))
        return fail("tile table: " + std::to_string(out->size()) + " entries, table_tiles " +
                    std::to_string(s.table_tiles));
    return true;
}

} // namespace cov
