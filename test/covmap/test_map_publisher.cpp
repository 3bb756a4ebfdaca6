// covmap publisher: tile versions, resync answers, the status.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "cov/wire/tile_codec.hpp"
#include "map_publisher.hpp"
#include "part_fixture.hpp"

using namespace covtest;

namespace {

// A publisher over a live grid of small_config()'s geometry, its workspace
// the whole grid, and a seeded writer of straight passes into live.
struct Bench {
    Parts parts;
    cov::GridPtr live = parts.grid();
    cov::RegionPtr region;
    cov::WorkspacePtr ws;
    cov::MapCounters counters;
    std::unique_ptr<cov::MapPublisher> pub;
    std::mt19937_64 rng{71};
    cov::MapCollector out;
    cov_objective_t obj{0.9, 0.95, 0.95, 0.985};

    Bench() {
        const double xy[] = {0, 0, 200, 0, 200, 150, 0, 150};
        cov_workspace_t *w = nullptr;
        EXPECT_EQ(cov_workspace_create(xy, 4, &w), COV_OK);
        ws.reset(w);
        cov_region_t *r = nullptr;
        EXPECT_EQ(cov_region_create(&parts.gc, w, &r), COV_OK);
        region.reset(r);
        pub.reset(new cov::MapPublisher(parts.grid(), region.get(), obj, 1.0, counters));
    }
    // a 20 m pass north at a random place
    void write_pass() {
        std::uniform_real_distribution<double> x(20, 180), y(10, 120);
        const double x0 = x(rng), y0 = y(rng);
        cov::Leg leg;
        leg.curve = "cobble-10m";
        for (int i = 0; i <= 20; i++)
            leg.samples.push_back(pose_of(Pose{i * 1000000, x0, y0 + i, 0.0, 1.0}));
        ASSERT_EQ(cov_pass_axis_from_heading(x0, y0, 0.0, &leg.axis), COV_OK);
        leg.a_done_m = INFINITY;
        ASSERT_EQ(cov::apply_leg(live.get(), parts.models, leg, true, true), COV_OK);
        pub->live_written();
    }
    cov::MapCollector::Output publish(int64_t utime) {
        cov::MapState st;
        st.base = live.get();
        pub->publish(live.get(), st, utime, out);
        return out.take();
    }
};

} // namespace

TEST(MapPublisher, TileVersionsOnlyIncreaseAndTheTableListsThem) {
    // GIVEN a live map written between 30 publications
    Bench b;
    std::map<std::pair<int32_t, int32_t>, int64_t> seen; // latest version sent per tile
    for (int p = 1; p <= 30; p++) {
        if (p > 1)
            b.write_pass();
        const auto o = b.publish(p * 1000000);
        ASSERT_TRUE(o.has_status);
        // THEN every tile sent carries a version no lower than its last one,
        // this publication's when it changed (the first is a full batch)
        for (const auto &t : o.tiles) {
            const auto key = std::make_pair(t.tx, t.ty);
            EXPECT_EQ(t.full, p == 1);
            if (!t.full) {
                EXPECT_EQ(t.version, t.publication);
                EXPECT_GT(t.version, seen[key]) << "tile " << t.tx << "," << t.ty;
            }
            seen[key] = t.version;
        }
        // AND the status table lists exactly the tiles with a version
        std::vector<cov::TileVersion> table;
        std::string err;
        ASSERT_TRUE(cov::decode_tile_table(o.status, &table, &err)) << err;
        size_t versioned = 0;
        for (const auto &kv : seen)
            versioned += kv.second > 0;
        ASSERT_EQ(table.size(), versioned);
        for (const auto &tv : table)
            EXPECT_EQ(b.pub->tile_version(tv.tx, tv.ty), tv.version);
        EXPECT_EQ(o.status.publication, p);
    }
    EXPECT_GT(seen.size(), 20u);
}

TEST(MapPublisher, AResyncAnswerCarriesExactlyTheAskedTiles) {
    // GIVEN a published map with some written tiles
    Bench b;
    b.publish(1000000);
    for (int i = 0; i < 8; i++)
        b.write_pass();
    b.publish(2000000);
    std::vector<int32_t> held;
    const int32_t TX = cov_grid_tiles_x(b.live.get()), TY = cov_grid_tiles_y(b.live.get());
    for (int32_t i = 0; i < TX * TY; i++)
        if (b.pub->tile_version(i % TX, i / TX) > 0)
            held.push_back(i);
    ASSERT_GT(held.size(), 6u);
    // WHEN a mirror asks for four held tiles, one twice, one never written
    // and one out of range
    int32_t blank = -1;
    for (int32_t i = 0; i < TX * TY && blank < 0; i++)
        if (b.pub->tile_version(i % TX, i / TX) == 0)
            blank = i;
    cov::coverage_resync_t r{};
    r.epoch = b.pub->epoch();
    r.tiles_x = TX;
    r.tiles = {held[0], held[2], held[2], held[4], held[6], blank, TX * TY + 3};
    r.n_tiles = static_cast<int32_t>(r.tiles.size());
    EXPECT_EQ(b.pub->on_resync(r), 5); // distinct and in range
    const auto o = b.publish(2500000);
    // THEN the answer is exactly the four held tiles, unchanged, at their versions
    std::set<int32_t> got;
    for (const auto &t : o.tiles) {
        EXPECT_FALSE(t.full);
        EXPECT_EQ(t.version, b.pub->tile_version(t.tx, t.ty));
        EXPECT_LT(t.version, t.publication);
        got.insert(t.ty * TX + t.tx);
    }
    EXPECT_EQ(got, (std::set<int32_t>{held[0], held[2], held[4], held[6]}));
    EXPECT_EQ(o.tiles.size(), 4u);
    EXPECT_EQ(b.counters.tiles_resent, 4);
    // AND the next publication repeats nothing; a request of another epoch
    // is answered with the whole map
    EXPECT_TRUE(b.publish(3000000).tiles.empty());
    r.epoch += 1;
    EXPECT_EQ(b.pub->on_resync(r), -1);
    const auto full = b.publish(3500000);
    EXPECT_EQ(full.tiles.size(), cov_grid_tiles_allocated(b.live.get()));
    EXPECT_TRUE(full.tiles.front().full);
    EXPECT_EQ(b.counters.resync_full, 1);
}

TEST(MapPublisher, CachedCriteriaEqualAFullEvaluation) {
    // GIVEN a map written and published repeatedly
    Bench b;
    for (int p = 1; p <= 10; p++) {
        b.write_pass();
        const auto o = b.publish(p * 1000000);
        // THEN the status's criteria are a full evaluation's, bit for bit
        cov_criteria_t c{};
        ASSERT_EQ(cov_criteria_eval(b.live.get(), b.region.get(), &b.obj, &c), COV_OK);
        EXPECT_EQ(o.status.mean_confidence, c.mean);
        EXPECT_EQ(o.status.frac16, c.frac16);
        EXPECT_EQ(o.status.cells_seen, static_cast<int64_t>(c.cells_seen));
        std::string why;
        EXPECT_TRUE(b.pub->check(b.live.get(), c, &why)) << why;
    }
    EXPECT_GT(b.publish(11000000).status.cells_seen, 1000);
}
