// test_tile_store.cpp — cold tiles (libcov/src/tile_store.c behind
// libcov/grid.h): tiles compressed in memory read and write exactly as
// uncompressed ones, through a small LRU cache; memory accounting. Every test
// runs with each of cov::io's codecs (zlib, zstd).
#include <random>
#include <vector>

#include "libcov/tile_zlib.h"
#include "libcov/tile_zstd.h"
#include "support.hpp"

using namespace covtest;

namespace {

constexpr int64_t kSecond_us = 1000000;

// The suite's codec (each test runs with each).
class ColdTiles : public testing::TestWithParam<const cov_tile_codec_t *> {};

// 8 x 6 tiles at K = 8; cold after 10 s of message time, through codec.
cov_grid_config_t cold_cfg(int32_t cache_tiles, const cov_tile_codec_t *codec) {
    cov_grid_config_t c =
        grid_config(0.0, 0.0, 0.5, 8 * COV_TILE_SIDE, 6 * COV_TILE_SIDE - 7, default_levels(8));
    c.cold_codec = codec;
    c.cold_after_us = 10 * kSecond_us;
    c.cold_cache_tiles = cache_tiles;
    return c;
}

cov_grid_config_t plain_cfg() {
    cov_grid_config_t c = cold_cfg(0, nullptr);
    c.cold_codec = nullptr;
    c.cold_after_us = 0;
    return c;
}

// Fuse seeded looks into a rectangle of cells of both grids: a strip as a pass
// would write it.
void write_strip(cov_grid_t *a, cov_grid_t *b, std::mt19937 &rng, int32_t x0, int32_t w) {
    const int K = cov_grid_levels_k(a);
    const int salt = std::uniform_int_distribution<int>(0, 1000)(rng);
    const int32_t H = cov_grid_config(a)->height_cells;
    for (int32_t iy = 0; iy < H; iy++)
        for (int32_t ix = x0; ix < x0 + w; ix++) {
            cov_q16_t look[COV_K_MAX];
            // alike over 8 x 8 cells, as a swath's looks are: compressible
            const int block = (ix / 8) * 7919 + (iy / 8) * 104729 + salt;
            const cov_q16_t m = static_cast<cov_q16_t>(2000 + (block % 58) * 1024);
            for (int k = 0; k < K; k++)
                look[k] = static_cast<cov_q16_t>(m + (COV_Q16_ONE - m) * k / K);
            cov_hist_fuse(K, cov_grid_cell_mut(a, ix, iy), look);
            cov_hist_fuse(K, cov_grid_cell_mut(b, ix, iy), look);
        }
}

// Every cell of a equals b's, read in a scattered order (so that a tiny cache
// evicts on almost every read), and the stamps are the same.
testing::AssertionResult same_cells(const cov_grid_t *a, const cov_grid_t *b, std::mt19937 &rng) {
    const cov_grid_config_t *c = cov_grid_config(a);
    const int K = c->levels.k;
    std::uniform_int_distribution<int32_t> x(0, c->width_cells - 1), y(0, c->height_cells - 1);
    for (int i = 0; i < 2500; i++) {
        const int32_t ix = x(rng), iy = y(rng);
        const cov_q16_t *p = cov_grid_cell(a, ix, iy), *q = cov_grid_cell(b, ix, iy);
        if ((p == nullptr) != (q == nullptr))
            return testing::AssertionFailure()
                   << "cell (" << ix << ", " << iy << ") allocated in one";
        for (int k = 0; p && k < K; k++)
            if (p[k] != q[k])
                return testing::AssertionFailure() << "cell (" << ix << ", " << iy << ") level "
                                                   << k << ": " << p[k] << " != " << q[k];
    }
    for (int32_t ty = 0; ty < cov_grid_tiles_y(a); ty++)
        for (int32_t tx = 0; tx < cov_grid_tiles_x(a); tx++)
            if (cov_grid_tile_generation(a, tx, ty) != cov_grid_tile_generation(b, tx, ty))
                return testing::AssertionFailure() << "tile (" << tx << ", " << ty << ") stamp";
    if (!cov_grid_equal(a, b))
        return testing::AssertionFailure() << "cov_grid_equal says they differ";
    return testing::AssertionSuccess();
}

// GIVEN a cold codec with a NULL function, cold_after_us <= 0 or a cache out
// of range WHEN created THEN COV_EINVAL.
TEST_P(ColdTiles, RejectsBadColdConfig) {
    const cov_tile_codec_t no_inflate = {"broken", GetParam()->bound, GetParam()->compress,
                                         nullptr};
    std::vector<cov_grid_config_t> bad(4, cold_cfg(2, GetParam()));
    bad[0].cold_codec = &no_inflate;
    bad[1].cold_after_us = 0;
    bad[2].cold_cache_tiles = -1;
    bad[3].cold_cache_tiles = 65537;
    for (size_t i = 0; i < bad.size(); i++) {
        cov_grid_t *g = nullptr;
        EXPECT_EQ(cov_grid_create(&bad[i], &g), COV_EINVAL) << "case " << i;
    }
}

// GIVEN a grid with a 2-tile cache and a grid without compression, written
// alike WHEN the tiles go cold, are read back in a scattered order (evicting),
// written again and cooled again THEN every cell and stamp equals the
// uncompressed grid's, and so do the criteria.
TEST_P(ColdTiles, ReadBackEqualsUncompressed) {
    Grid a = make_grid(cold_cfg(2, GetParam())), b = make_grid(plain_cfg());
    std::mt19937 rng(7);
    int64_t t = 0;
    for (int pass = 0; pass < 6; pass++, t += 4 * kSecond_us) {
        write_strip(a.get(), b.get(), rng, pass * 40, 50); // overlapping strips, as tracks
        ASSERT_EQ(cov_grid_cool(a.get(), t, nullptr), COV_OK);
        ASSERT_TRUE(same_cells(a.get(), b.get(), rng)) << "after pass " << pass;
    }
    size_t cooled = 0;
    ASSERT_EQ(cov_grid_cool(a.get(), t + 20 * kSecond_us, &cooled), COV_OK);
    EXPECT_GT(cooled, 0u);
    EXPECT_EQ(cov_grid_tiles_cold(a.get()), cov_grid_tiles_allocated(a.get()))
        << "every tile unwritten for 20 s is cold";
    EXPECT_TRUE(same_cells(a.get(), b.get(), rng));
    EXPECT_GT(cov_grid_cold_inflations(a.get()), 100u) << "the tiny cache evicted and re-inflated";

    const double box[] = {0, 0, 128, 0, 128, 93, 0, 93}; // most of the grid, m
    cov_workspace_t *ws = nullptr;
    ASSERT_EQ(cov_workspace_create(box, 4, &ws), COV_OK);
    cov_region_t *r = nullptr;
    ASSERT_EQ(cov_region_create(cov_grid_config(b.get()), ws, &r), COV_OK);
    cov_workspace_destroy(ws);
    const cov_objective_t obj{0.9, 0.5, 0.5, 0.6};
    cov_criteria_t ca{}, cb{};
    EXPECT_EQ(cov_criteria_eval(a.get(), r, &obj, &ca), COV_OK);
    EXPECT_EQ(cov_criteria_eval(b.get(), r, &obj, &cb), COV_OK);
    EXPECT_EQ(ca.mean, cb.mean);
    EXPECT_EQ(ca.frac16, cb.frac16);
    EXPECT_EQ(ca.cells_seen, cb.cells_seen);
    cov_region_destroy(r);
}

// GIVEN a grid with cold tiles WHEN cloned, the clone written, the source
// assigned into a grid without compression and a cold tile shared THEN the
// source keeps its values, the copies equal it, and a write to a cold tile
// passes the hook the tile's old values.
TEST_P(ColdTiles, SharingAndHooks) {
    Grid a = make_grid(cold_cfg(2, GetParam())), b = make_grid(plain_cfg());
    std::mt19937 rng(11);
    write_strip(a.get(), b.get(), rng, 10, 150);
    ASSERT_EQ(cov_grid_cool(a.get(), 60 * kSecond_us, nullptr), COV_OK);
    ASSERT_GT(cov_grid_tiles_cold(a.get()), 0u);
    Grid c = clone(a.get());
    EXPECT_EQ(cov_grid_tiles_shared_with(a.get(), c.get()), cov_grid_tiles_allocated(a.get()));
    EXPECT_TRUE(cov_grid_tile_same(a.get(), c.get(), 1, 1)) << "shared, so equal without a read";
    Grid p = make_grid(plain_cfg());
    ASSERT_EQ(cov_grid_assign(p.get(), a.get()), COV_OK);
    EXPECT_EQ(cov_grid_tiles_shared_with(p.get(), a.get()), 0u) << "inflated for a plain grid";
    EXPECT_TRUE(same_cells(p.get(), b.get(), rng));

    struct Seen {
        std::vector<cov_q16_t> old;
    } seen;
    cov_grid_set_write_hook(
        c.get(),
        [](void *ctx, int32_t, int32_t, const cov_q16_t *old) {
            auto *s = static_cast<Seen *>(ctx);
            s->old.assign(old, old + COV_TILE_CELLS * 8);
        },
        &seen);
    const std::vector<cov_q16_t> before(cov_grid_tile(b.get(), 1, 1),
                                        cov_grid_tile(b.get(), 1, 1) + COV_TILE_CELLS * 8);
    cov_q16_t *w = cov_grid_cell_mut(c.get(), 40, 40);
    ASSERT_NE(w, nullptr);
    w[0] = 1;
    EXPECT_EQ(seen.old, before) << "the hook saw the cold tile's values";
    EXPECT_TRUE(same_cells(a.get(), b.get(), rng)) << "the source is unchanged";
    EXPECT_EQ(cov_grid_cell(c.get(), 40, 40)[0], 1);
    EXPECT_FALSE(cov_grid_tile_same(a.get(), c.get(), 1, 1)) << "the write gave c its own tile";
    EXPECT_TRUE(cov_grid_tile_same(a.get(), c.get(), 7, 5)) << "both unallocated";

    Grid d = make_grid(cold_cfg(3, GetParam()));
    ASSERT_EQ(cov_grid_tile_share(d.get(), a.get(), 2, 2), COV_OK);
    EXPECT_EQ(std::vector<cov_q16_t>(cov_grid_tile(d.get(), 2, 2),
                                     cov_grid_tile(d.get(), 2, 2) + COV_TILE_CELLS * 8),
              std::vector<cov_q16_t>(cov_grid_tile(b.get(), 2, 2),
                                     cov_grid_tile(b.get(), 2, 2) + COV_TILE_CELLS * 8));
}

// GIVEN a written grid WHEN its tiles go cold THEN its memory falls by about
// the compression ratio and never below the directory, the grids sharing the
// cold buffers count them once, and a write makes a tile hot again (counted
// in full).
TEST_P(ColdTiles, MemoryAccounting) {
    Grid a = make_grid(cold_cfg(4, GetParam())), b = make_grid(plain_cfg());
    std::mt19937 rng(3);
    write_strip(a.get(), b.get(), rng, 0, 8 * COV_TILE_SIDE);
    const size_t tiles = cov_grid_tiles_allocated(a.get());
    const size_t tb = cov_grid_tile_bytes(a.get());
    const size_t hot = cov_grid_memory_bytes(a.get());
    EXPECT_GE(hot, tiles * tb);
    ASSERT_EQ(cov_grid_cool(a.get(), 11 * kSecond_us, nullptr), COV_OK);
    const size_t cold = cov_grid_memory_bytes(a.get());
    EXPECT_EQ(cov_grid_tiles_cold(a.get()), tiles);
    EXPECT_LT(cold, hot / 3) << "hot " << hot << " B, cold " << cold << " B";
    EXPECT_GT(cold, cov_grid_memory_bytes(b.get()) - tiles * tb) << "at least the directory";

    Grid c = clone(a.get());
    const cov_grid_t *both[2] = {a.get(), c.get()};
    const size_t dir_c = cov_grid_memory_bytes(make_grid(cold_cfg(4, GetParam())).get());
    EXPECT_LE(cov_grid_memory_bytes_of(both, 2), cold + dir_c + 4 * tb)
        << "the shared cold buffers are counted once";

    ASSERT_NE(cov_grid_tile_mut(a.get(), 0, 0), nullptr);
    EXPECT_EQ(cov_grid_tiles_cold(a.get()), tiles - 1);
    EXPECT_GT(cov_grid_memory_bytes(a.get()), cold + tb / 2) << "the written tile is hot";
}

// GIVEN a tile written at t WHEN cooled before t + cold_after_us THEN it stays
// hot; at or after THEN cold; a clock going back is refused.
TEST_P(ColdTiles, ColdOnlyAfterColdAfter) {
    Grid a = make_grid(cold_cfg(2, GetParam())), b = make_grid(plain_cfg());
    std::mt19937 rng(5);
    ASSERT_EQ(cov_grid_cool(a.get(), 100 * kSecond_us, nullptr), COV_OK);
    write_strip(a.get(), b.get(), rng, 0, 10);
    size_t n = 0;
    ASSERT_EQ(cov_grid_cool(a.get(), 109 * kSecond_us, &n), COV_OK);
    EXPECT_EQ(n, 0u);
    ASSERT_EQ(cov_grid_cool(a.get(), 111 * kSecond_us, &n), COV_OK);
    EXPECT_EQ(n, cov_grid_tiles_allocated(a.get()));
    EXPECT_EQ(cov_grid_cool(a.get(), 50 * kSecond_us, &n), COV_EINVAL);
    EXPECT_EQ(cov_grid_cool(nullptr, 0, &n), COV_EINVAL);
    Grid p = make_grid(plain_cfg());
    EXPECT_EQ(cov_grid_cool(p.get(), 0, &n), COV_OK) << "without a codec: nothing to do";
    EXPECT_EQ(n, 0u);
}

// GIVEN a tile's values and their compression by the grid's codec WHEN the
// bytes are set as the tile THEN it is cold at once, reads the values, is
// stamped, equals a grid given the values; bad lengths and a grid without a
// codec are refused.
TEST_P(ColdTiles, SetColdKeepsTheBytesAndReadsTheValues) {
    Grid a = make_grid(cold_cfg(2, GetParam())), b = make_grid(plain_cfg());
    std::mt19937 rng(13);
    write_strip(a.get(), b.get(), rng, 40, 20);
    const size_t n = COV_TILE_CELLS * 8;
    const std::vector<cov_q16_t> v(cov_grid_tile(b.get(), 1, 2), cov_grid_tile(b.get(), 1, 2) + n);
    std::vector<uint8_t> z(GetParam()->bound(2 * n)), work(2 * n);
    const size_t len = GetParam()->compress(v.data(), 2 * n, z.data(), z.size(), work.data());
    ASSERT_GT(len, 0u);
    ASSERT_LT(len, 2 * n);
    Grid c = make_grid(cold_cfg(2, GetParam()));
    const uint64_t before = cov_grid_tile_generation(c.get(), 1, 2);
    ASSERT_EQ(cov_grid_tile_set_cold(c.get(), 1, 2, z.data(), len), COV_OK);
    EXPECT_EQ(cov_grid_tiles_cold(c.get()), 1u);
    EXPECT_GT(cov_grid_tile_generation(c.get(), 1, 2), before);
    EXPECT_EQ(
        std::vector<cov_q16_t>(cov_grid_tile(c.get(), 1, 2), cov_grid_tile(c.get(), 1, 2) + n), v);
    Grid d = make_grid(plain_cfg());
    ASSERT_EQ(cov_grid_tile_set(d.get(), 1, 2, v.data()), COV_OK);
    EXPECT_EQ(cov_grid_equal(c.get(), d.get()), 1);
    EXPECT_EQ(cov_grid_tile_set_cold(c.get(), 1, 2, z.data(), 0), COV_EINVAL);
    EXPECT_EQ(cov_grid_tile_set_cold(c.get(), 1, 2, z.data(), 2 * n), COV_EINVAL);
    EXPECT_EQ(cov_grid_tile_set_cold(c.get(), 8, 0, z.data(), len), COV_ERANGE);
    EXPECT_EQ(cov_grid_tile_set_cold(d.get(), 1, 2, z.data(), len), COV_EINVAL);
}

// GIVEN a grid whose tiles are all cold and one of them cached WHEN every
// tile is read once (cov_grid_tile_once, as the criteria and map files read)
// THEN the values are the plain grid's, the cache did not grow (memory
// unchanged) and the cached tile is still cached (no inflation to read it).
TEST_P(ColdTiles, ASweepTileByTileNeitherGrowsNorEvictsTheCache) {
    Grid a = make_grid(cold_cfg(8, GetParam())), b = make_grid(plain_cfg());
    std::mt19937 rng(19);
    write_strip(a.get(), b.get(), rng, 0, 8 * COV_TILE_SIDE);
    ASSERT_EQ(cov_grid_cool(a.get(), 60 * kSecond_us, nullptr), COV_OK);
    ASSERT_EQ(cov_grid_tiles_cold(a.get()), cov_grid_tiles_allocated(a.get()));
    const size_t n = COV_TILE_CELLS * 8;
    ASSERT_NE(cov_grid_tile(a.get(), 3, 3), nullptr); // cached
    const size_t bytes = cov_grid_memory_bytes(a.get());
    const uint64_t before = cov_grid_cold_inflations(a.get());
    size_t read = 0;
    for (int32_t ty = 0; ty < cov_grid_tiles_y(a.get()); ty++)
        for (int32_t tx = 0; tx < cov_grid_tiles_x(a.get()); tx++) {
            const cov_q16_t *p = cov_grid_tile_once(a.get(), tx, ty);
            const cov_q16_t *q = cov_grid_tile(b.get(), tx, ty);
            ASSERT_EQ(p == nullptr, q == nullptr) << tx << ", " << ty;
            if (p) {
                EXPECT_EQ(std::vector<cov_q16_t>(p, p + n), std::vector<cov_q16_t>(q, q + n));
                read++;
            }
        }
    EXPECT_GT(read, 20u);
    EXPECT_EQ(cov_grid_cold_inflations(a.get()), before + read - 1) << "the cached one is not";
    EXPECT_EQ(cov_grid_memory_bytes(a.get()), bytes) << "the cache did not grow";
    (void)cov_grid_tile(a.get(), 3, 3);
    EXPECT_EQ(cov_grid_cold_inflations(a.get()), before + read - 1) << "still cached";
}

// A codec that counts its inflations and passes everything to `real`.
struct CountingCodec {
    static const cov_tile_codec_t *real;
    static int inflations;
    static int inflate(const void *src, size_t len, void *dst, size_t n, void *work) {
        inflations++;
        return real->inflate(src, len, dst, n, work);
    }
    static size_t bound(size_t n) { return real->bound(n); }
    static size_t compress(const void *src, size_t n, void *dst, size_t cap, void *work) {
        return real->compress(src, n, dst, cap, work);
    }
};
const cov_tile_codec_t *CountingCodec::real = nullptr;
int CountingCodec::inflations = 0;

// GIVEN a cold tile WHEN overwritten whole (cov_grid_tile_set) THEN it is
// not inflated first (no hook needs its old values), holds the new values and
// is hot; with a hook the hook sees the old values.
TEST_P(ColdTiles, TileSetOnAColdTileDoesNotInflateIt) {
    CountingCodec::real = GetParam();
    const cov_tile_codec_t counting = {"counting", CountingCodec::bound, CountingCodec::compress,
                                       CountingCodec::inflate};
    Grid a = make_grid(cold_cfg(2, &counting)), b = make_grid(plain_cfg());
    std::mt19937 rng(17);
    write_strip(a.get(), b.get(), rng, 0, 60);
    ASSERT_EQ(cov_grid_cool(a.get(), 60 * kSecond_us, nullptr), COV_OK);
    const size_t cold = cov_grid_tiles_cold(a.get());
    ASSERT_GT(cold, 1u);
    const size_t n = COV_TILE_CELLS * 8;
    const std::vector<cov_q16_t> old(cov_grid_tile(b.get(), 0, 0),
                                     cov_grid_tile(b.get(), 0, 0) + n);
    CountingCodec::inflations = 0;
    std::vector<cov_q16_t> v(n, 1234);
    ASSERT_EQ(cov_grid_tile_set(a.get(), 1, 0, v.data()), COV_OK);
    EXPECT_EQ(CountingCodec::inflations, 0);
    EXPECT_EQ(cov_grid_tiles_cold(a.get()), cold - 1);
    EXPECT_EQ(
        std::vector<cov_q16_t>(cov_grid_tile(a.get(), 1, 0), cov_grid_tile(a.get(), 1, 0) + n), v);
    std::vector<cov_q16_t> seen;
    cov_grid_set_write_hook(
        a.get(),
        [](void *ctx, int32_t, int32_t, const cov_q16_t *o) {
            static_cast<std::vector<cov_q16_t> *>(ctx)->assign(o, o + COV_TILE_CELLS * 8);
        },
        &seen);
    ASSERT_EQ(cov_grid_tile_set(a.get(), 0, 0, v.data()), COV_OK);
    EXPECT_EQ(seen, old);
    EXPECT_EQ(CountingCodec::inflations, 1) << "once, for the hook";
}

INSTANTIATE_TEST_SUITE_P(Codecs, ColdTiles,
                         testing::Values(cov_tile_codec_zlib(), cov_tile_codec_zstd()),
                         [](const testing::TestParamInfo<const cov_tile_codec_t *> &i) {
                             return std::string(i.param == cov_tile_codec_zlib() ? "zlib" : "zstd");
                         });

} // namespace
