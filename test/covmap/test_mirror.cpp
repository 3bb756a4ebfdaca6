// COVERAGE_TILE mirror: exact copy bit for bit; a lost, refused or stale tile
// is found from the COVERAGE_STATUS version table and repaired tile by tile
// (or by a full batch); a tile of a format version this build does not read is
// refused (the codec and its versions: test_tile_codec.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <set>

#include "cov/wire/lcm_convert.hpp"
#include "cov/wire/mirror.hpp"
#include "cov/wire/tile_codec.hpp"
#include "libcov/tile_zstd.h"
#include "map_fixture.hpp"

using namespace covtest;

namespace {

// The map core -> mirror link, losing a seeded fraction of the tiles and of the
// repair requests; after every status the mirror asks and the core answers.
struct LossyLink {
    cov::MapCore &core;
    cov::MapCollector &sink; ///< where core's outputs go
    cov::TileMirror &mirror;
    double drop;
    std::mt19937_64 rng;
    int64_t dropped = 0, sent = 0, rounds = 0, false_exact = 0, exact_checks = 0;

    LossyLink(cov::MapCore &c, cov::MapCollector &o, cov::TileMirror &m, double f, uint64_t seed)
        : core(c), sink(o), mirror(m), drop(f), rng(seed) {}
    bool lose() { return std::uniform_real_distribution<double>(0, 1)(rng) < drop; }
    // exact() must never be claimed for a mirror that differs from the map
    void check_exact_means_equal() {
        if (!mirror.exact())
            return;
        exact_checks++;
        if (cov_grid_equal(mirror.grid(), core.live()) != 1)
            false_exact++;
    }
    // returns true if the output had a status
    bool deliver(const cov::MapCollector::Output &out) {
        for (const auto &t : out.tiles) {
            sent++;
            if (lose()) {
                dropped++;
                continue;
            }
            EXPECT_NE(mirror.apply(t), cov::TileMirror::Result::kInvalid);
        }
        if (!out.has_status)
            return false;
        mirror.check_status(out.status);
        check_exact_means_equal();
        return true;
    }
    void flush(int max_rounds) {
        if (!deliver(sink.take()))
            return;
        for (int r = 0; r < max_rounds && !mirror.exact(); r++) {
            cov::coverage_resync_t req;
            if (!mirror.repair_request(core.last_utime(), &req, "test"))
                break;
            rounds++;
            if (lose())
                continue;
            core.on_resync(req);
            core.publish_now(&sink);
            deliver(sink.take());
        }
    }
};

// Every tile and the status of one survey, without loss.
struct Stream {
    std::vector<cov::MapCollector::Output> outs;
};
Stream record(cov::MapCore &core, const Survey &sv) {
    Stream st;
    cov::MapCollector sink;
    core.publish_now(&sink);
    st.outs.push_back(sink.take());
    for (const auto &e : sv.events) {
        feed(core, e, &sink);
        auto out = sink.take();
        if (!out.tiles.empty() || out.has_status)
            st.outs.push_back(std::move(out));
    }
    return st;
}

/// Every tile and status of the stream into the mirror, in order, none lost.
void replay_all(cov::TileMirror &mirror, const Stream &st) {
    for (const auto &o : st.outs) {
        for (const auto &t : o.tiles)
            mirror.apply(t);
        if (o.has_status)
            mirror.check_status(o.status);
    }
}

} // namespace

TEST(Mirror, RebuiltFromTilesEqualsTheMapBitForBit) {
    // GIVEN a 3-leg survey and a mirror fed every COVERAGE_TILE covmap publishes
    Survey sv = make_survey(21, 3);
    auto core = make_core();
    cov::MapCollector sink;
    cov::TileMirror mirror;
    size_t tiles = 0, checked = 0;
    for (const auto &e : sv.events) {
        ASSERT_TRUE(feed(*core, e, &sink));
        auto out = sink.take();
        for (const auto &t : out.tiles) {
            ASSERT_NE(mirror.apply(t), cov::TileMirror::Result::kInvalid);
            tiles++;
        }
        if (out.has_status) {
            // THEN after every publication the mirror equals the live map exactly
            EXPECT_TRUE(mirror.check_status(out.status));
            ASSERT_TRUE(mirror.grid());
            ASSERT_TRUE(cov_grid_equal(mirror.grid(), core->live()))
                << "at publication " << out.status.publication;
            EXPECT_FALSE(mirror.needs_resync());
            checked++;
        }
    }
    EXPECT_GT(tiles, 50u);
    EXPECT_GT(checked, 100u);
    EXPECT_EQ(mirror.gaps(), 0);
}

TEST(Mirror, WithColdTilesItKeepsWhatItReceivesCompressedAndStillEqualsTheMap) {
    // GIVEN a 3-leg survey, a mirror with cold tiles (zstd, 300 s, a cache of
    // 2 inflated tiles) and one without
    Survey sv = make_survey(21, 3);
    auto core = make_core();
    cov::MapCollector sink;
    cov::TileMirror cold, plain;
    cold.set_cold(cov_tile_codec_zstd(), 300 * 1000000LL, 2); // a read cache of 2 tiles
    size_t checked = 0;
    for (const auto &e : sv.events) {
        ASSERT_TRUE(feed(*core, e, &sink));
        auto out = sink.take();
        // WHEN both are fed every tile and status covmap publishes
        for (const auto &t : out.tiles) {
            ASSERT_NE(cold.apply(t), cov::TileMirror::Result::kInvalid);
            ASSERT_NE(plain.apply(t), cov::TileMirror::Result::kInvalid);
        }
        if (!out.has_status)
            continue;
        EXPECT_TRUE(cold.check_status(out.status));
        plain.check_status(out.status);
        // THEN after every publication the cold one equals the map bit for bit
        ASSERT_EQ(cov_grid_equal(cold.grid(), core->live()), 1)
            << "at publication " << out.status.publication;
        // AND every tile it holds is compressed, well before 300 s (the survey
        // is shorter): a received tile is compressed at once
        EXPECT_EQ(cov_grid_tiles_cold(cold.grid()), cov_grid_tiles_allocated(cold.grid()));
        checked++;
    }
    EXPECT_GT(checked, 100u);
    EXPECT_EQ(cov_grid_tiles_cold(plain.grid()), 0u);
    // AND it holds a fraction of the plain mirror's memory
    EXPECT_LT(cov_grid_memory_bytes(cold.grid()), cov_grid_memory_bytes(plain.grid()) / 3);
}

TEST(Mirror, ADroppedTileIsDetectedAndAFullResyncRepairsIt) {
    // GIVEN a survey whose tile stream loses one message mid-way, statuses kept
    Survey sv = make_survey(22, 2);
    auto core = make_core();
    cov::MapCollector sink;
    cov::TileMirror mirror;
    bool dropped = false;
    int64_t status_seq = 0;
    for (const auto &e : sv.events) {
        feed(*core, e, &sink);
        auto out = sink.take();
        for (const auto &t : out.tiles) {
            if (!dropped && t.seq == 40) {
                dropped = true;
                continue;
            }
            mirror.apply(t);
        }
        if (out.has_status) {
            mirror.check_status(out.status);
            status_seq = out.status.tile_seq_next;
            if (dropped)
                break; // the first status after the loss
        }
    }
    ASSERT_TRUE(dropped);
    // THEN at the next status the mirror knows it is incomplete
    EXPECT_TRUE(mirror.needs_resync());
    EXPECT_FALSE(mirror.exact());
    EXPECT_GE(mirror.gaps(), 1);
    // WHEN it receives a full batch and its status
    core->request_resync();
    core->publish_now(&sink);
    auto out = sink.take();
    ASSERT_FALSE(out.tiles.empty());
    EXPECT_TRUE(out.tiles.front().full);
    for (const auto &t : out.tiles)
        mirror.apply(t);
    ASSERT_TRUE(out.has_status);
    // THEN it is exact again
    EXPECT_TRUE(mirror.check_status(out.status));
    EXPECT_FALSE(mirror.needs_resync());
    EXPECT_TRUE(cov_grid_equal(mirror.grid(), core->live()));
    EXPECT_GT(out.status.tile_seq_next, status_seq);
}

TEST(Mirror, CorruptCompressedPayloadIsRefused) {
    // GIVEN a real compressed tile from covmap, with its zstd frame damaged
    Survey sv = make_survey(24, 1);
    auto core = make_core();
    cov::MapCollector sink;
    std::vector<cov::coverage_tile_t> tiles;
    for (const auto &e : sv.events) {
        feed(*core, e, &sink);
        for (auto &t : sink.take().tiles)
            tiles.push_back(t);
    }
    ASSERT_FALSE(tiles.empty());
    size_t zipped = 0;
    for (const auto &t : tiles)
        zipped += t.encoding == cov::coverage_tile_t::ENCODING_ZSTD_LE16;
    EXPECT_GT(zipped, 0u);
    cov::TileMirror mirror;
    auto bad = tiles.front();
    ASSERT_EQ(bad.encoding, cov::coverage_tile_t::ENCODING_ZSTD_LE16);
    bad.data[bad.data.size() / 2] ^= 0xFF;
    // THEN it is refused, counted and said why
    EXPECT_EQ(mirror.apply(bad), cov::TileMirror::Result::kInvalid);
    EXPECT_EQ(mirror.invalid(), 1);
    EXPECT_NE(mirror.last_error().find("zstd payload corrupt"), std::string::npos)
        << mirror.last_error();
    EXPECT_EQ(mirror.applied(), 0);
}

TEST(Mirror, InconsistentTileIsRefused) {
    cov::TileMirror mirror;
    cov::coverage_tile_t t{};
    t.k = 16;
    t.levels.assign(3, 0.9); // wrong length
    t.batch_size = 1;
    t.n_values = 1024 * 16;
    t.encoding = cov::coverage_tile_t::ENCODING_RAW_LE16;
    t.n_bytes = 2 * 1024 * 16;
    t.data.resize(2 * 1024 * 16);
    t.format_version = cov::coverage_tile_t::FORMAT_VERSION;
    EXPECT_EQ(mirror.apply(t), cov::TileMirror::Result::kInvalid);
    EXPECT_EQ(mirror.invalid(), 1);
    EXPECT_EQ(mirror.format_refused(), 0);
    EXPECT_FALSE(mirror.grid()); // nothing was built from it
}

namespace {
// Tile (tx, ty) of a and b holds the same values (a tile not allocated is all ones).
bool same_tile(const cov_grid_t *a, const cov_grid_t *b, int32_t tx, int32_t ty) {
    const size_t nv = static_cast<size_t>(COV_TILE_CELLS) * cov_grid_levels_k(a);
    const std::vector<cov_q16_t> ones(nv, COV_Q16_ONE);
    const cov_q16_t *da = cov_grid_tile(a, tx, ty), *db = cov_grid_tile(b, tx, ty);
    return std::equal(da ? da : ones.data(), (da ? da : ones.data()) + nv, db ? db : ones.data());
}
} // namespace

TEST(Mirror, ATileOfAnotherFormatVersionIsRefusedAndTheMirrorIsExactOrMissingNeverWrong) {
    // GIVEN every publication of a 2-leg survey, the second half of the tiles
    // written in payload format 3 (a newer writer)
    Survey sv = make_survey(38, 2);
    auto core = make_core();
    Stream st = record(*core, sv);
    cov::MapCollector sink;
    core->publish_now(&sink); // a final status of the map as it is now
    st.outs.push_back(sink.take());
    cov::TileMirror mirror;
    const size_t half = st.outs.size() / 2;
    std::set<int64_t> refused; // tile indices, ty * tiles_x + tx
    int64_t refused_msgs = 0;
    for (size_t i = 0; i < st.outs.size(); i++) {
        for (cov::coverage_tile_t t : st.outs[i].tiles) {
            if (i < half) {
                mirror.apply(t);
                continue;
            }
            t.format_version = 3;
            // THEN each is refused, counted, and the refusal names the field and the versions
            EXPECT_EQ(mirror.apply(t), cov::TileMirror::Result::kInvalid);
            EXPECT_EQ(mirror.last_error(), "tile (" + std::to_string(t.tx) + ", " +
                                               std::to_string(t.ty) +
                                               ") format_version 3, this build reads 1 and 2");
            refused.insert(int64_t{t.ty} * cov_grid_tiles_x(core->live()) + t.tx);
            refused_msgs++;
        }
        if (st.outs[i].has_status)
            mirror.check_status(st.outs[i].status);
    }
    ASSERT_GT(refused.size(), 5u);
    EXPECT_EQ(mirror.format_refused(), refused_msgs);
    EXPECT_EQ(mirror.invalid(), refused_msgs);
    // AND the mirror is not exact: the table names exactly the refused tiles missing
    EXPECT_FALSE(mirror.exact());
    EXPECT_EQ(mirror.missing_tiles(), static_cast<int64_t>(refused.size()));
    cov::coverage_resync_t req;
    ASSERT_TRUE(mirror.repair_request(core->last_utime(), &req, "test"));
    ASSERT_FALSE(req.full);
    EXPECT_EQ(std::set<int64_t>(req.tiles.begin(), req.tiles.end()), refused);
    // AND every tile it does not ask for equals the map's: missing, never wrong
    const int32_t nx = cov_grid_tiles_x(core->live()), ny = cov_grid_tiles_y(core->live());
    int64_t compared = 0;
    for (int32_t ty = 0; ty < ny; ty++)
        for (int32_t tx = 0; tx < nx; tx++)
            if (!refused.count(int64_t{ty} * nx + tx)) {
                EXPECT_TRUE(same_tile(mirror.grid(), core->live(), tx, ty))
                    << "tile (" << tx << ", " << ty << ") held wrong";
                compared++;
            }
    EXPECT_GT(compared, 0);
    // WHEN the map answers the request in this build's format
    core->on_resync(req);
    core->publish_now(&sink);
    auto ans = sink.take();
    for (const auto &t : ans.tiles)
        EXPECT_EQ(mirror.apply(t), cov::TileMirror::Result::kApplied);
    // THEN the mirror is exact and equal to the map
    ASSERT_TRUE(ans.has_status);
    EXPECT_TRUE(mirror.check_status(ans.status));
    EXPECT_EQ(cov_grid_equal(mirror.grid(), core->live()), 1);
}

// ---- per-tile repair ---------------------------------------------------------

TEST(MirrorRepair, TheStatusTableAgreesAfterEveryLossFreePublication) {
    // GIVEN a 3-leg survey and a mirror fed every tile and status
    Survey sv = make_survey(31, 3);
    auto core = make_core();
    cov::MapCollector sink;
    cov::TileMirror mirror;
    int statuses = 0;
    core->publish_now(&sink);
    std::vector<cov::MapCollector::Output> outs;
    outs.push_back(sink.take());
    for (size_t k = 0; k <= sv.events.size(); k++) {
        if (k > 0) {
            feed(*core, sv.events[k - 1], &sink);
            outs.push_back(sink.take());
        }
        for (const auto &t : outs.back().tiles) {
            // THEN every tile carries the core's epoch and its current version
            EXPECT_EQ(t.epoch, core->epoch());
            EXPECT_EQ(t.version, core->tile_version(t.tx, t.ty));
            if (!(t.full && t.batch_size == 1)) {
                EXPECT_GE(t.version, 1); // (0: the one tile of the empty map)
            }
        }
        for (const auto &t : outs.back().tiles)
            mirror.apply(t);
        if (!outs.back().has_status)
            continue;
        // THEN after every status the mirror is exact, by the table, and equal to the map
        EXPECT_TRUE(mirror.check_status(outs.back().status));
        EXPECT_TRUE(mirror.exact());
        EXPECT_FALSE(mirror.needs_resync());
        EXPECT_EQ(mirror.missing_tiles(), 0);
        ASSERT_EQ(cov_grid_equal(mirror.grid(), core->live()), 1);
        cov::coverage_resync_t req;
        EXPECT_FALSE(mirror.repair_request(1, &req));
        statuses++;
    }
    EXPECT_GT(statuses, 100);
    EXPECT_EQ(mirror.gaps(), 0);
    EXPECT_EQ(mirror.tiles_missing_detected(), 0);
    EXPECT_EQ(mirror.requests(), 0);
}

TEST(MirrorRepair, ThirtyPercentTileAndRequestLossIsRepairedTileByTile) {
    // GIVEN a 4-leg survey whose tiles AND repair requests lose 30 % at random
    Survey sv = make_survey(32, 4);
    auto core = make_core();
    cov::MapCollector sink;
    cov::TileMirror mirror;
    LossyLink link(*core, sink, mirror, 0.3, 4242);
    core->publish_now(
        &sink); // the first, full publication (a few hundred tiles, 30 % of them lost)
    link.flush(8);
    int statuses = 0, exact_after = 0;
    for (const auto &e : sv.events) {
        feed(*core, e, &sink);
        const int64_t pub = core->publication();
        link.flush(8); // WHEN after every status the mirror asks and the core answers
        if (core->publication() == pub)
            continue; // nothing published for this event
        statuses++;
        exact_after += mirror.exact();
    }
    // WHEN the loop settles (more rounds at the end, as before a decision)
    core->publish_now(&sink);
    link.flush(64);
    // THEN the mirror is exact and equal to the map bit for bit
    EXPECT_TRUE(mirror.exact());
    EXPECT_EQ(cov_grid_equal(mirror.grid(), core->live()), 1);
    // AND it never claimed exactness while it differed from the map
    EXPECT_EQ(link.false_exact, 0);
    EXPECT_GT(link.exact_checks, 100);
    // AND the losses were seen and repaired tile by tile, without a full batch
    EXPECT_GT(link.dropped, 50);
    EXPECT_GT(mirror.gaps(), 10);
    EXPECT_GT(mirror.tiles_missing_detected(), 50);
    EXPECT_EQ(mirror.tiles_repaired(), mirror.tiles_missing_detected());
    EXPECT_EQ(mirror.full_requests(), 0);
    EXPECT_EQ(core->counters().resync_full, 0);
    EXPECT_GT(exact_after, statuses * 9 / 10);
}

TEST(MirrorRepair, TheRequestNamesExactlyTheMissingAndTheStaleTiles) {
    // GIVEN every publication of a 2-leg survey
    Survey sv = make_survey(33, 2);
    auto core = make_core();
    cov::MapCollector sink;
    Stream st = record(*core, sv);
    // a tile sent in several publications: the mirror will miss its LAST version
    std::map<std::pair<int32_t, int32_t>, std::vector<const cov::coverage_tile_t *>> by_tile;
    for (const auto &o : st.outs)
        for (const auto &t : o.tiles)
            by_tile[{t.tx, t.ty}].push_back(&t);
    const cov::coverage_tile_t *stale_last = nullptr; // lost: the mirror keeps the one before
    const cov::coverage_tile_t *never = nullptr;      // a tile sent once, lost
    for (const auto &kv : by_tile) {
        if (!stale_last && kv.second.size() >= 3 && kv.second.back()->version > 1)
            stale_last = kv.second.back();
        if (!never && kv.second.size() == 1 && kv.second.back()->version > 1)
            never = kv.second.back();
    }
    ASSERT_TRUE(stale_last && never);
    cov::TileMirror mirror;
    for (size_t i = 0; i < st.outs.size(); i++) {
        for (const auto &t : st.outs[i].tiles)
            if (&t != stale_last && &t != never)
                mirror.apply(t);
        if (st.outs[i].has_status && i + 1 < st.outs.size())
            mirror.check_status(st.outs[i].status);
    }
    // WHEN the last status arrives
    const cov::coverage_status_t &last =
        st.outs.back().has_status ? st.outs.back().status : st.outs[st.outs.size() - 2].status;
    EXPECT_FALSE(mirror.check_status(last));
    // THEN the mirror knows exactly which two tiles it lacks or holds stale
    EXPECT_EQ(mirror.missing_tiles(), 2);
    EXPECT_FALSE(mirror.exact());
    EXPECT_TRUE(mirror.needs_resync());
    cov::coverage_resync_t req;
    ASSERT_TRUE(mirror.repair_request(last.utime, &req, "test"));
    EXPECT_FALSE(req.full);
    EXPECT_EQ(req.epoch, core->epoch());
    EXPECT_EQ(req.publication, last.publication);
    const int32_t TX = cov_grid_tiles_x(core->live());
    std::vector<int32_t> want = {stale_last->ty * TX + stale_last->tx, never->ty * TX + never->tx};
    std::sort(want.begin(), want.end());
    EXPECT_EQ(req.tiles, want);
    EXPECT_EQ(req.n_tiles, 2);
    // WHEN the core answers
    EXPECT_EQ(core->on_resync(req), 2);
    core->publish_now(&sink);
    auto ans = sink.take();
    // THEN with just those two tiles (the map did not change), at their versions
    ASSERT_EQ(ans.tiles.size(), 2u);
    for (const auto &t : ans.tiles) {
        EXPECT_FALSE(t.full);
        EXPECT_EQ(t.version, core->tile_version(t.tx, t.ty));
        mirror.apply(t);
    }
    EXPECT_TRUE(mirror.check_status(ans.status));
    EXPECT_TRUE(mirror.exact());
    EXPECT_EQ(cov_grid_equal(mirror.grid(), core->live()), 1);
    EXPECT_EQ(mirror.tiles_repaired(), 2);
}

TEST(MirrorRepair, ALostLastTileIsFoundFromTheTable) {
    // GIVEN a stream whose very last tile is lost
    Survey sv = make_survey(34, 1);
    auto core = make_core();
    cov::MapCollector sink;
    Stream st = record(*core, sv);
    const cov::coverage_tile_t *lost = nullptr;
    for (const auto &o : st.outs)
        for (const auto &t : o.tiles)
            lost = &t;
    ASSERT_TRUE(lost);
    cov::TileMirror mirror;
    const cov::coverage_status_t *status = nullptr;
    for (const auto &o : st.outs) {
        for (const auto &t : o.tiles)
            if (&t != lost)
                mirror.apply(t);
        if (o.has_status) {
            status = &o.status;
            mirror.check_status(o.status);
        }
    }
    // THEN the table shows it (no later tile could) and the request names it alone
    EXPECT_FALSE(mirror.exact());
    EXPECT_EQ(mirror.missing_tiles(), 1);
    EXPECT_GE(mirror.gaps(), 1);
    cov::coverage_resync_t req;
    ASSERT_TRUE(mirror.repair_request(status->utime, &req));
    ASSERT_EQ(req.tiles.size(), 1u);
    EXPECT_EQ(req.tiles[0], lost->ty * cov_grid_tiles_x(core->live()) + lost->tx);
}

TEST(MirrorRepair, AHeldTileTheTableDoesNotListIsCleared) {
    // GIVEN an exact mirror and a stray copy of a real tile placed on a tile the
    // map never touched, with an old version (as left behind by a map that dropped it)
    Survey sv = make_survey(35, 1);
    auto core = make_core();
    cov::MapCollector sink;
    Stream st = record(*core, sv);
    cov::TileMirror mirror;
    replay_all(mirror, st);
    ASSERT_TRUE(mirror.exact());
    const cov::coverage_status_t last = st.outs.back().status;
    cov::coverage_tile_t stray =
        st.outs.back().tiles.empty() ? st.outs[1].tiles.front() : st.outs.back().tiles.front();
    for (const auto &o : st.outs)
        for (const auto &t : o.tiles)
            if (t.version > 1 && t.n_bytes > stray.n_bytes)
                stray = t; // much coverage
    bool found = false;    // a tile the map never touched
    for (int32_t ty = 1; ty < cov_grid_tiles_y(core->live()) && !found; ty++)
        for (int32_t tx = 1; tx < cov_grid_tiles_x(core->live()) && !found; tx++)
            if (!cov_grid_tile(core->live(), tx, ty)) {
                stray.tx = tx;
                stray.ty = ty;
                found = true;
            }
    ASSERT_TRUE(found);
    ASSERT_EQ(core->tile_version(stray.tx, stray.ty), 0);
    stray.version = 1;
    stray.seq = mirror.next_seq() - 1; // a repeated seq: nothing beyond the status
    stray.publication = last.publication;
    stray.batch_index = 0;
    stray.batch_size = 1;
    mirror.apply(stray);
    ASSERT_NE(cov_grid_equal(mirror.grid(), core->live()), 1);
    // WHEN the next status comes
    core->publish_now(&sink);
    auto o = sink.take();
    ASSERT_TRUE(o.tiles.empty());
    // THEN the mirror clears it by itself: exact and equal again
    EXPECT_TRUE(mirror.check_status(o.status));
    EXPECT_EQ(mirror.tiles_cleared(), 1);
    EXPECT_EQ(cov_grid_equal(mirror.grid(), core->live()), 1);
}

TEST(MirrorRepair, TilesOfALaterPublicationWaitForItsStatus) {
    // GIVEN an exact mirror
    Survey sv = make_survey(36, 1);
    auto core = make_core();
    cov::MapCollector sink;
    Stream st = record(*core, sv);
    size_t last_with_tiles = 0;
    for (size_t i = 0; i < st.outs.size(); i++)
        if (!st.outs[i].tiles.empty() && st.outs[i].has_status)
            last_with_tiles = i;
    ASSERT_GT(last_with_tiles, 1u);
    cov::TileMirror mirror;
    for (size_t i = 0; i < last_with_tiles; i++) {
        for (const auto &t : st.outs[i].tiles)
            mirror.apply(t);
        if (st.outs[i].has_status)
            mirror.check_status(st.outs[i].status);
    }
    ASSERT_TRUE(mirror.exact());
    // WHEN the tiles of the next publication arrive but its status not yet
    for (const auto &t : st.outs[last_with_tiles].tiles)
        mirror.apply(t);
    // THEN the mirror is not exact for the previous table, and has nothing to ask
    EXPECT_FALSE(mirror.exact());
    cov::coverage_resync_t req;
    EXPECT_FALSE(mirror.repair_request(1, &req));
    // WHEN the status comes THEN exact
    EXPECT_TRUE(mirror.check_status(st.outs[last_with_tiles].status));
}

TEST(MirrorRepair, AnOlderVersionOfATileNeverReplacesANewerOne) {
    Survey sv = make_survey(37, 1);
    auto core = make_core();
    cov::MapCollector sink;
    Stream st = record(*core, sv);
    std::map<std::pair<int32_t, int32_t>, std::vector<const cov::coverage_tile_t *>> by_tile;
    for (const auto &o : st.outs)
        for (const auto &t : o.tiles)
            by_tile[{t.tx, t.ty}].push_back(&t);
    cov::TileMirror mirror;
    replay_all(mirror, st);
    ASSERT_TRUE(mirror.exact());
    // WHEN an old version of a tile arrives late (reordered)
    const cov::coverage_tile_t *old = nullptr;
    for (const auto &kv : by_tile)
        if (kv.second.size() >= 2 && kv.second.front()->version < kv.second.back()->version)
            old = kv.second.front();
    ASSERT_TRUE(old);
    cov::coverage_tile_t late = *old;
    late.seq = mirror.next_seq();
    late.publication = mirror.table_publication() + 1;
    late.batch_index = 0;
    late.batch_size = 1;
    mirror.apply(late);
    // THEN it is ignored: the map held is still the latest
    EXPECT_EQ(mirror.stale(), 1);
    EXPECT_EQ(cov_grid_equal(mirror.grid(), core->live()), 1);
}

TEST(MirrorRepair, ANewEpochEmptiesTheMirrorAndTheOldOneIsIgnored) {
    // GIVEN a mirror exact against covmap process A
    Survey sv = make_survey(38, 2);
    auto a = make_core();
    cov::MapCollector a_out;
    cov::TileMirror mirror;
    Stream sa = record(*a, sv);
    for (const auto &o : sa.outs) {
        for (const auto &t : o.tiles)
            mirror.apply(t);
        if (o.has_status)
            mirror.check_status(o.status);
    }
    ASSERT_TRUE(mirror.exact());
    const int64_t epoch_a = a->epoch();
    // WHEN covmap restarts (process B, its first publication later in message time,
    // it has the second leg only) and only its status reaches the mirror
    auto b = make_core();
    cov::MapCollector b_out;
    cov::MapCollector::Output ob;
    for (size_t k = sv.events.size() / 2; k < sv.events.size(); k++) {
        feed(*b, sv.events[k], &b_out);
        auto o = b_out.take();
        ob.tiles.insert(ob.tiles.end(), o.tiles.begin(), o.tiles.end());
        if (o.has_status) {
            ob.has_status = true;
            ob.status = o.status;
        }
    }
    ASSERT_TRUE(ob.has_status);
    ASSERT_GT(ob.status.table_tiles, 0);
    ASSERT_GT(b->epoch(), epoch_a);
    EXPECT_FALSE(mirror.check_status(ob.status));
    // THEN everything the table lists is missing and the rest was dropped
    EXPECT_EQ(mirror.epoch(), b->epoch());
    EXPECT_EQ(mirror.missing_tiles(), ob.status.table_tiles);
    // WHEN a late message of A arrives THEN it is ignored
    mirror.apply(sa.outs.back().tiles.empty() ? sa.outs[1].tiles.front()
                                              : sa.outs.back().tiles.front());
    mirror.check_status(sa.outs.back().status);
    EXPECT_EQ(mirror.epoch(), b->epoch());
    EXPECT_GE(mirror.stale(), 2);
    // WHEN B's tiles arrive THEN exact against B
    for (const auto &t : ob.tiles)
        mirror.apply(t);
    EXPECT_TRUE(mirror.check_status(ob.status));
    EXPECT_EQ(cov_grid_equal(mirror.grid(), b->live()), 1);
}

TEST(MirrorRepair, LongRequestsAreCappedAndTheRestFollows) {
    // GIVEN a mirror that received only the status of a map of many tiles
    Survey sv = make_survey(39, 3);
    auto core = make_core();
    cov::MapCollector sink;
    Stream st = record(*core, sv);
    cov::TileMirror mirror;
    const cov::coverage_status_t &last = st.outs.back().status;
    ASSERT_GT(last.table_tiles, 10);
    mirror.check_status(last);
    // THEN it asks by tiles (the first to arrive gives the geometry), at most
    // max_tiles at a time, each tile once
    cov::coverage_resync_t req;
    EXPECT_EQ(mirror.missing_tiles(), last.table_tiles);
    std::set<int32_t> asked;
    for (int round = 0; round < 100 && !mirror.exact(); round++) {
        ASSERT_TRUE(mirror.repair_request(last.utime, &req, "test", 7));
        EXPECT_FALSE(req.full);
        EXPECT_LE(req.tiles.size(), 7u);
        for (int32_t i : req.tiles)
            EXPECT_TRUE(asked.insert(i).second) << "asked twice: " << i;
        core->on_resync(req);
        core->publish_now(&sink);
        auto o = sink.take();
        for (const auto &t : o.tiles)
            mirror.apply(t);
        mirror.check_status(o.status);
    }
    EXPECT_TRUE(mirror.exact());
    EXPECT_EQ(cov_grid_equal(mirror.grid(), core->live()), 1);
}

TEST(MirrorRepair, AnUndecodableTableLeavesTheMirrorInexactAndItAsksForEverything) {
    Survey sv = make_survey(40, 1);
    auto core = make_core();
    cov::MapCollector sink;
    Stream st = record(*core, sv);
    cov::TileMirror mirror;
    replay_all(mirror, st);
    ASSERT_TRUE(mirror.exact());
    cov::coverage_status_t bad = st.outs.back().status;
    ASSERT_GT(bad.n_table_bytes, 4);
    bad.table[bad.table.size() / 2] ^= 0x5a;
    bad.table.resize(bad.table.size() - 2);
    bad.n_table_bytes = static_cast<int32_t>(bad.table.size());
    EXPECT_FALSE(mirror.check_status(bad));
    EXPECT_FALSE(mirror.exact());
    EXPECT_EQ(mirror.tables_invalid(), 1);
    cov::coverage_resync_t req;
    ASSERT_TRUE(mirror.repair_request(1, &req));
    EXPECT_TRUE(req.full);
    // a full request is answered with the whole map, which makes it exact again
    EXPECT_EQ(core->on_resync(req), -1);
    core->publish_now(&sink);
    auto o = sink.take();
    for (const auto &t : o.tiles)
        mirror.apply(t);
    EXPECT_TRUE(mirror.check_status(o.status));
    EXPECT_EQ(cov_grid_equal(mirror.grid(), core->live()), 1);
}

// ---- the table codec and the wire pre-checks ---------------------------------

TEST(TileTable, ATwoKilometreMapStaysCompactAndRoundTrips) {
    // GIVEN a 2 km x 2 km map at 0.5 m (125 x 125 = 15625 tiles), every tile
    // allocated, versions as a north-south survey leaves them (column by column,
    // a publication every few tiles, then a fold re-stamping whole columns)
    const int32_t TX = 125, TY = 125;
    std::vector<cov::TileVersion> e;
    std::mt19937_64 rng(7);
    int64_t pub = 1;
    for (int32_t tx = 0; tx < TX; tx++) {
        for (int32_t ty = 0; ty < TY; ty++) {
            if (rng() % 3 == 0)
                pub++;
            e.push_back({tx, ty, pub});
        }
        if (tx % 3 == 2) // a fold: the last three columns take one version
            for (size_t i = e.size() - 3 * TY; i < e.size(); i++)
                e[i].version = pub + 1;
        pub += 2;
    }
    cov::coverage_status_t s{};
    s.publication = pub + 10;
    cov::encode_tile_table(TX, TY, e, &s);
    // THEN the encoded table is small enough for every status (< 24 KiB)
    EXPECT_EQ(s.table_tiles, TX * TY);
    EXPECT_LT(s.n_table_bytes, 24 * 1024) << s.n_table_bytes;
    std::printf("2 km map, survey-like versions: %d tiles, table %d bytes\n", s.table_tiles,
                s.n_table_bytes);
    std::vector<cov::TileVersion> back;
    std::string err;
    ASSERT_TRUE(cov::decode_tile_table(s, &back, &err)) << err;
    ASSERT_EQ(back.size(), e.size());
    for (size_t i = 0; i < e.size(); i++) {
        EXPECT_EQ(back[i].tx, e[i].tx);
        EXPECT_EQ(back[i].ty, e[i].ty);
        ASSERT_EQ(back[i].version, e[i].version);
    }
    // AND even unrelated random versions of 20 bits stay under 64 KiB
    for (auto &x : e)
        x.version = 1 + static_cast<int64_t>(rng() % (1 << 20));
    s.publication = 1 << 21;
    cov::encode_tile_table(TX, TY, e, &s);
    EXPECT_LT(s.n_table_bytes, 64 * 1024) << s.n_table_bytes;
    std::printf("2 km map, random 20-bit versions: table %d bytes\n", s.n_table_bytes);
    ASSERT_TRUE(cov::decode_tile_table(s, &back, &err)) << err;
    EXPECT_EQ(back.size(), e.size());
}

TEST(TileTable, OutOfRangeOrInconsistentTablesAreRefused) {
    cov::coverage_status_t s{};
    s.publication = 10;
    cov::encode_tile_table(4, 3, {{1, 2, 5}, {0, 0, 10}, {3, 1, 7}}, &s);
    std::vector<cov::TileVersion> out;
    std::string err;
    ASSERT_TRUE(cov::decode_tile_table(s, &out, &err)) << err;
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].tx, 0); // column-major order
    EXPECT_EQ(out[2].tx, 3);
    cov::coverage_status_t bad = s;
    bad.publication = 9; // a version above the publication
    EXPECT_FALSE(cov::decode_tile_table(bad, &out, &err));
    bad = s;
    bad.table_tiles = 2;
    EXPECT_FALSE(cov::decode_tile_table(bad, &out, &err));
    bad = s;
    bad.tiles_y = 2; // entry (1, 2) falls outside
    EXPECT_FALSE(cov::decode_tile_table(bad, &out, &err));
    bad = s;
    bad.n_table_bytes++;
    EXPECT_FALSE(cov::decode_tile_table(bad, &out, &err));
    bad = s;
    bad.table_encoding = 9;
    EXPECT_FALSE(cov::decode_tile_table(bad, &out, &err));
}

namespace {
template <typename Msg> std::vector<uint8_t> encode_msg(const Msg &m) {
    std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
    EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
    return b;
}
int32_t be32(const std::vector<uint8_t> &b, size_t off) {
    return static_cast<int32_t>((uint32_t{b.at(off)} << 24) | (uint32_t{b.at(off + 1)} << 16) |
                                (uint32_t{b.at(off + 2)} << 8) | b.at(off + 3));
}
void put_be32(std::vector<uint8_t> *b, size_t off, int32_t v) {
    for (int i = 0; i < 4; ++i)
        b->at(off + static_cast<size_t>(i)) =
            static_cast<uint8_t>(static_cast<uint32_t>(v) >> (24 - 8 * i));
}
} // namespace

TEST(TileTable, StatusAndResyncArrayLengthsArePrecheckedBeforeDecode) {
    // GIVEN a real status (with a table and an error text) and a repair request
    Survey sv = make_survey(41, 1);
    auto core = make_core();
    cov::MapCollector sink;
    Stream st = record(*core, sv);
    cov::coverage_status_t s = st.outs.back().status;
    s.last_error = "some error";
    ASSERT_GT(s.n_table_bytes, 0);
    std::vector<uint8_t> b = encode_msg(s);
    const size_t off = 218 + 4 + s.last_error.size() + 1 + 21;
    // THEN the length field sits where the pre-check reads it and the message decodes
    ASSERT_EQ(be32(b, off), s.n_table_bytes);
    cov::coverage_status_t out;
    EXPECT_TRUE(cov::decode_lcm(b.data(), static_cast<uint32_t>(b.size()), &out));
    EXPECT_EQ(out.table, s.table);
    // WHEN n_table_bytes claims 300 MB THEN decode_lcm refuses it (before allocating)
    put_be32(&b, off, 300000000);
    EXPECT_FALSE(cov::lcm_arrays_fit(&out, b.data(), static_cast<uint32_t>(b.size())));
    EXPECT_FALSE(cov::decode_lcm(b.data(), static_cast<uint32_t>(b.size()), &out));

    cov::coverage_resync_t r{};
    r.requester = "test";
    r.tiles = {1, 5, 9};
    r.n_tiles = 3;
    std::vector<uint8_t> rb = encode_msg(r);
    ASSERT_EQ(be32(rb, 37), 3);
    cov::coverage_resync_t rout;
    EXPECT_TRUE(cov::decode_lcm(rb.data(), static_cast<uint32_t>(rb.size()), &rout));
    EXPECT_EQ(rout.tiles, r.tiles);
    put_be32(&rb, 37, 300000000);
    EXPECT_FALSE(cov::decode_lcm(rb.data(), static_cast<uint32_t>(rb.size()), &rout));
}

// ---- geometry larger than any map covmap builds -------------------------------

TEST(MirrorLimits, AStatusOrTileClaimingAHugeGridIsRefusedBeforeAnyAllocation) {
    // GIVEN an empty mirror and a valid status of a small map
    Survey sv = make_survey(40, 1);
    auto core = make_core();
    cov::MapCollector sink;
    Stream st = record(*core, sv);
    cov::TileMirror mirror;
    // WHEN a status claims 2048 x 2048 tiles (4.2e6 > kMaxMapTiles; its
    // per-tile state alone would be ~110 MB, and the wire allows 32768 x 32768)
    cov::coverage_status_t big = st.outs.back().status;
    big.tiles_x = 2048;
    big.tiles_y = 2048;
    cov::encode_tile_table(2048, 2048, {{5, 5, 1}}, &big);
    ASSERT_GT(int64_t{big.tiles_x} * big.tiles_y, cov::kMaxMapTiles);
    // THEN it is refused as an invalid table and the mirror stays inexact
    EXPECT_FALSE(mirror.check_status(big));
    EXPECT_EQ(mirror.tables_invalid(), 1);
    std::vector<cov::TileVersion> out;
    std::string err;
    EXPECT_FALSE(cov::decode_tile_table(big, &out, &err));
    EXPECT_NE(err.find("more than 1048576"), std::string::npos) << err;
    // WHEN a tile claims a 1e6 x 1e6-cell grid THEN it is refused as invalid
    cov::coverage_tile_t t = st.outs.front().tiles.at(0);
    t.width_cells = 1000000;
    t.height_cells = 1000000;
    EXPECT_EQ(mirror.apply(t), cov::TileMirror::Result::kInvalid);
    cov_grid_config_t gc{};
    EXPECT_FALSE(cov::grid_config_from_tile(t, &gc, &err));
    EXPECT_NE(err.find("1000000 x 1000000 cells"), std::string::npos) << err;
    // AND the real stream still makes it exact afterwards
    replay_all(mirror, st);
    EXPECT_TRUE(mirror.exact());
    EXPECT_EQ(cov_grid_equal(mirror.grid(), core->live()), 1);
}

TEST(MirrorLimits, CovmapRefusesAMapLargerThanSubscribersAccept) {
    // GIVEN a 20 km x 20 km map at 0.5 m (1250 x 1250 = 1.56e6 tiles)
    cov::MapConfig cfg;
    cfg.width_m = 20000;
    cfg.height_m = 20000;
    std::string err;
    // THEN covmap refuses it, naming the size and the limit
    try {
        cov::MapCore::create(cfg, {});
        ADD_FAILURE() << "a 1.56e6-tile map was accepted";
    } catch (const cov::ConfigError &e) {
        err = e.what();
    }
    EXPECT_NE(err.find("1562500 tiles"), std::string::npos) << err;
    // AND 16 km x 16 km (1e6 tiles) is accepted (the directory only, no tile;
    // a small workspace keeps the region raster quick)
    cfg.width_m = 16000;
    cfg.height_m = 16000;
    cfg.workspace_xy_m = {0, 0, 300, 0, 300, 200, 0, 200};
    EXPECT_NO_THROW(cov::MapCore::create(cfg, {}));
}
