// COVERAGE_TILE mirror: exact copy bit for bit; a lost tile is detected and a
// resync repairs it.
#include <gtest/gtest.h>

#include <random>

#include "map_fixture.hpp"
#include "mirror.hpp"

using namespace covtest;

TEST(Mirror, RebuiltFromTilesEqualsTheMapBitForBit)
{
    // GIVEN a 3-leg survey and a mirror fed every COVERAGE_TILE covmap publishes
    Survey sv = make_survey(21, 3);
    auto core = make_core();
    cov::TileMirror mirror;
    size_t tiles = 0, checked = 0;
    for (const auto& e : sv.events) {
        ASSERT_TRUE(feed(*core, e));
        auto out = core->take_output();
        for (const auto& t : out.tiles) {
            ASSERT_NE(mirror.apply(t), cov::TileMirror::Result::kInvalid);
            tiles++;
        }
        if (out.has_status) {
            // THEN after every publication the mirror equals the live map exactly
            EXPECT_TRUE(mirror.check_status(out.status.tile_seq_next));
            ASSERT_TRUE(mirror.grid());
            ASSERT_TRUE(cov_grid_equal(mirror.grid(), core->live())) << "at publication "
                                                                     << out.status.publication;
            EXPECT_FALSE(mirror.needs_resync());
            checked++;
        }
    }
    EXPECT_GT(tiles, 50u);
    EXPECT_GT(checked, 100u);
    EXPECT_EQ(mirror.gaps(), 0);
}

TEST(Mirror, ADroppedTileIsDetectedAndAResyncRepairsIt)
{
    // GIVEN a survey whose tile stream loses one message mid-way
    Survey sv = make_survey(22, 2);
    auto core = make_core();
    cov::TileMirror mirror;
    bool dropped = false;
    int64_t status_seq = 0;
    for (const auto& e : sv.events) {
        feed(*core, e);
        auto out = core->take_output();
        for (const auto& t : out.tiles) {
            if (!dropped && t.seq == 40) {
                dropped = true;
                continue;
            }
            mirror.apply(t);
        }
        if (out.has_status) status_seq = out.status.tile_seq_next;
    }
    ASSERT_TRUE(dropped);
    // THEN the mirror knows it is incomplete
    EXPECT_TRUE(mirror.needs_resync());
    EXPECT_GE(mirror.gaps(), 1);
    // WHEN it asks for a resync and receives the full batch
    core->request_resync();
    core->publish_now();
    auto out = core->take_output();
    ASSERT_FALSE(out.tiles.empty());
    EXPECT_TRUE(out.tiles.front().full);
    for (const auto& t : out.tiles) mirror.apply(t);
    // THEN it is exact again
    EXPECT_FALSE(mirror.needs_resync());
    EXPECT_TRUE(mirror.check_status(out.status.tile_seq_next));
    EXPECT_TRUE(cov_grid_equal(mirror.grid(), core->live()));
    EXPECT_GT(out.status.tile_seq_next, status_seq);
}

TEST(Mirror, ALostLastTileIsDetectedFromTheStatus)
{
    // GIVEN a stream where the final tile of the last publication is lost
    Survey sv = make_survey(23, 1);
    auto core = make_core();
    cov::TileMirror mirror;
    std::vector<cov::coverage_tile_t> all;
    int64_t seq_next = 0;
    for (const auto& e : sv.events) {
        feed(*core, e);
        auto out = core->take_output();
        for (auto& t : out.tiles) all.push_back(t);
        if (out.has_status) seq_next = out.status.tile_seq_next;
    }
    ASSERT_GT(all.size(), 2u);
    for (size_t i = 0; i + 1 < all.size(); i++) mirror.apply(all[i]);
    // THEN the per-tile checks cannot see it, but the status's tile_seq_next can
    EXPECT_FALSE(mirror.check_status(seq_next));
    EXPECT_TRUE(mirror.needs_resync());
}

TEST(Mirror, CorruptCompressedPayloadIsRefused)
{
    // GIVEN a real compressed tile from covmap, with its zlib stream damaged
    Survey sv = make_survey(24, 1);
    auto core = make_core();
    std::vector<cov::coverage_tile_t> tiles;
    for (const auto& e : sv.events) {
        feed(*core, e);
        for (auto& t : core->take_output().tiles) tiles.push_back(t);
    }
    ASSERT_FALSE(tiles.empty());
    size_t zipped = 0;
    for (const auto& t : tiles) zipped += t.encoding == cov::coverage_tile_t::ENCODING_ZLIB_LE16;
    EXPECT_GT(zipped, 0u);
    cov::TileMirror mirror;
    auto bad = tiles.front();
    ASSERT_EQ(bad.encoding, cov::coverage_tile_t::ENCODING_ZLIB_LE16);
    bad.data[bad.data.size() / 2] ^= 0xFF;
    // THEN it is refused and the mirror asks for a resync
    EXPECT_EQ(mirror.apply(bad), cov::TileMirror::Result::kInvalid);
    EXPECT_TRUE(mirror.needs_resync());
}

TEST(Mirror, InconsistentTileIsRefused)
{
    cov::TileMirror mirror;
    cov::coverage_tile_t t{};
    t.k = 16;
    t.levels.assign(3, 0.9);  // wrong length
    t.batch_size = 1;
    t.n_values = 1024 * 16;
    t.encoding = cov::coverage_tile_t::ENCODING_RAW_LE16;
    t.n_bytes = 2 * 1024 * 16;
    t.data.resize(2 * 1024 * 16);
    EXPECT_EQ(mirror.apply(t), cov::TileMirror::Result::kInvalid);
    EXPECT_TRUE(mirror.needs_resync());
}
