// covmap core: sliding window (eq. 15), provisional looks, legs, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "cov/wire/mirror.hpp"
#include "cov/wire/tile_codec.hpp"
#include "map_fixture.hpp"

using namespace covtest;

namespace {

// the core's wrap to [-pi, pi)
double wrap(double a) {
    a = std::fmod(a + M_PI, 2 * M_PI);
    if (a < 0)
        a += 2 * M_PI;
    return a - M_PI;
}

// The map that applying the smoothed poses directly gives: one pass per leg
// from the trajectory samples, axis along the first sample's heading (the
// core's leg rule), legs in time order, on an empty grid.
cov_grid_t *direct_smoothed_map(cov::MapCore &core, const Survey &sv, int legs) {
    cov_grid_t *g = nullptr;
    EXPECT_EQ(cov_grid_create(cov_grid_config(core.live()), &g), COV_OK);
    cov_curve_t *c = nullptr;
    cov_curve_preset("cobble-10m", &c);
    cov_lookmodel_t *lm = nullptr;
    cov_lookmodel_create(c, &cov_grid_config(g)->levels, &lm);
    for (const auto &e : sv.events) {
        if (e.kind != Event::kTrajectory || e.traj.window_id >= legs)
            continue;
        std::vector<cov_pose_sample_t> s;
        for (const auto &p : e.traj.samples) {
            cov_pose_sample_t q{};
            q.utime = p.utime;
            q.x_m = p.x_m;
            q.y_m = p.y_m;
            q.heading_rad = wrap(p.heading_rad);
            q.cov_xx_m2 = p.pos_cov[0];
            q.cov_yy_m2 = p.pos_cov[3];
            s.push_back(q);
        }
        cov_pass_axis_t ax;
        cov_pass_axis_from_heading(s[0].x_m, s[0].y_m, s[0].heading_rad, &ax);
        EXPECT_EQ(
            cov_pass_apply_range(g, lm, s.data(), s.size(), &ax, -INFINITY, INFINITY, nullptr),
            COV_OK);
    }
    cov_lookmodel_destroy(lm);
    cov_curve_destroy(c);
    return g;
}

size_t count_seen(const cov_grid_t *g) {
    size_t n = 0, cur = 0;
    int32_t tx, ty;
    const int K = cov_grid_levels_k(g);
    while (cov_grid_next_tile(g, &cur, &tx, &ty)) {
        const cov_q16_t *t = cov_grid_tile(g, tx, ty);
        for (int i = 0; i < COV_TILE_CELLS; i++)
            n += t[i * K] != COV_Q16_ONE;
    }
    return n;
}

} // namespace

TEST(MapCore, RecomputeOnSmoothingGivesTheDirectSmoothedMap) {
    // GIVEN a 3-leg survey whose filtered poses drift several metres from the smoothed ones
    Survey sv = make_survey(11, 3);
    auto core = make_core();
    // WHEN the whole stream (filtered NAV, then NAV_TRAJECTORY per leg) is fed
    for (const auto &e : sv.events)
        ASSERT_TRUE(feed(*core, e));
    // THEN the published map equals the map of the smoothed poses applied directly
    cov_grid_t *expect = direct_smoothed_map(*core, sv, 3);
    EXPECT_TRUE(cov_grid_equal(core->live(), expect));
    EXPECT_TRUE(cov_grid_equal(core->base(), expect));
    EXPECT_EQ(core->last_window_id(), 2);
    EXPECT_EQ(core->provisional_legs(), 0u);
    cov_grid_destroy(expect);
}

TEST(MapCore, ProvisionalLooksNeverSurviveTheFold) {
    // GIVEN the first leg fed up to (not including) its NAV_TRAJECTORY
    Survey sv = make_survey(12, 1, 5.0, 0.15);
    auto core = make_core();
    size_t i = 0;
    for (; sv.events[i].kind != Event::kTrajectory; i++)
        ASSERT_TRUE(feed(*core, sv.events[i]));
    cov_grid_t *before = nullptr;
    ASSERT_EQ(cov_grid_clone(core->live(), &before), COV_OK);
    EXPECT_GT(count_seen(before), 1000u);    // provisional looks are there
    EXPECT_EQ(count_seen(core->base()), 0u); // and only there
    // WHEN the smoothed window arrives
    ASSERT_TRUE(feed(*core, sv.events[i]));
    // THEN cells seen only by the drifted filtered path are unseen again
    cov_grid_t *expect = direct_smoothed_map(*core, sv, 1);
    const cov_grid_config_t *gc = cov_grid_config(expect);
    size_t only_provisional = 0;
    for (int32_t iy = 0; iy < gc->height_cells; iy++)
        for (int32_t ix = 0; ix < gc->width_cells; ix++) {
            const cov_q16_t *b = cov_grid_cell(before, ix, iy);
            const cov_q16_t *e = cov_grid_cell(expect, ix, iy);
            const bool seen_before = b && b[0] != COV_Q16_ONE;
            const bool seen_smoothed = e && e[0] != COV_Q16_ONE;
            if (seen_before && !seen_smoothed) {
                only_provisional++;
                const cov_q16_t *now = cov_grid_cell(core->live(), ix, iy);
                ASSERT_TRUE(!now || now[0] == COV_Q16_ONE)
                    << "provisional look survived at cell " << ix << "," << iy;
            }
        }
    EXPECT_GT(only_provisional, 100u) << "the fixture must move coverage for this test to bite";
    EXPECT_FALSE(cov_grid_equal(before, core->live()));
    EXPECT_TRUE(cov_grid_equal(expect, core->live()));
    cov_grid_destroy(before);
    cov_grid_destroy(expect);
}

TEST(MapCore, IncrementalProvisionalPassEqualsOnePass) {
    // GIVEN one leg of filtered NAV at 5 Hz, applied incrementally as it arrives
    Survey sv = make_survey(13, 1);
    auto core = make_core();
    for (const auto &e : sv.events) {
        if (e.kind != Event::kTrajectory) {
            ASSERT_TRUE(feed(*core, e));
        }
    }
    // WHEN the same filtered poses are applied as one pass
    cov_grid_t *g = nullptr;
    ASSERT_EQ(cov_grid_create(cov_grid_config(core->live()), &g), COV_OK);
    cov_curve_t *c = nullptr;
    cov_curve_preset("cobble-10m", &c);
    cov_lookmodel_t *lm = nullptr;
    cov_lookmodel_create(c, &cov_grid_config(g)->levels, &lm);
    std::vector<cov_pose_sample_t> s;
    for (const auto &p : sv.filtered[0]) {
        cov_pose_sample_t q{};
        q.utime = p.utime;
        q.x_m = p.x;
        q.y_m = p.y;
        q.heading_rad = wrap(p.heading);
        q.cov_xx_m2 = q.cov_yy_m2 = p.var;
        s.push_back(q);
    }
    cov_pass_axis_t ax;
    cov_pass_axis_from_heading(s[0].x_m, s[0].y_m, s[0].heading_rad, &ax);
    ASSERT_EQ(cov_pass_apply_range(g, lm, s.data(), s.size(), &ax, -INFINITY, INFINITY, nullptr),
              COV_OK);
    // THEN the two maps are identical bit for bit
    EXPECT_TRUE(cov_grid_equal(g, core->live()));
    EXPECT_GT(count_seen(g), 1000u);
    cov_lookmodel_destroy(lm);
    cov_curve_destroy(c);
    cov_grid_destroy(g);
}

TEST(MapCore, ARepublishedWindowReplacesItsFoldAndIsNeverCountedTwice) {
    // GIVEN a folded 2-leg survey
    Survey sv = make_survey(14, 2);
    auto core = make_core();
    for (const auto &e : sv.events)
        ASSERT_TRUE(feed(*core, e));
    cov_grid_t *ref = nullptr;
    ASSERT_EQ(cov_grid_clone(core->live(), &ref), COV_OK);
    std::vector<const Event *> trajs;
    for (const auto &e : sv.events)
        if (e.kind == Event::kTrajectory)
            trajs.push_back(&e);
    // WHEN the last NAV_TRAJECTORY is delivered again (covnav re-publishes a
    // window extended to a later fix of the same surfacing)
    auto again = trajs.back()->traj;
    again.utime += 1000;
    EXPECT_TRUE(core->on_trajectory(again, nullptr));
    // THEN the refold waits for the next publication (at most one refold per
    // publication period), and is then redone from the base before the
    // window: the map is unchanged
    EXPECT_EQ(core->counters().redo_deferred, 1);
    EXPECT_TRUE(cov_grid_equal(ref, core->live()));
    core->publish_now(nullptr);
    EXPECT_TRUE(cov_grid_equal(ref, core->live()));
    // WHEN it is re-published with different smoothed poses (shifted 5 m east)
    auto moved = again;
    moved.utime += 1000;
    for (auto &p : moved.samples)
        p.x_m += 5.0;
    EXPECT_TRUE(core->on_trajectory(moved, nullptr));
    EXPECT_TRUE(cov_grid_equal(ref, core->live())); // not yet: held for the publication
    core->publish_now(nullptr);
    // THEN the map is the first window plus the moved second one, not both versions
    auto other = make_core();
    for (const auto &e : sv.events) {
        if (e.kind == Event::kTrajectory && e.traj.window_id == 1) {
            ASSERT_TRUE(other->on_trajectory(moved, nullptr));
        } else {
            ASSERT_TRUE(feed(*other, e));
        }
    }
    EXPECT_TRUE(cov_grid_equal(other->live(), core->live()));
    EXPECT_FALSE(cov_grid_equal(ref, core->live()));
    // AND an older window is refused and counted, the map unchanged
    auto old = trajs.front()->traj;
    old.utime = moved.utime + 1000;
    EXPECT_FALSE(core->on_trajectory(old, nullptr));
    EXPECT_EQ(core->counters().trajectory_rejected, 1);
    EXPECT_TRUE(cov_grid_equal(other->live(), core->live()));
    cov_grid_destroy(ref);
}

TEST(MapCore, AVoidWindowDropsItsLooksAndRemovesItsEarlierFold) {
    // GIVEN a 3-leg survey whose second window covnav publishes void (a reset:
    // no samples), and the same survey without its second leg at all
    Survey sv = make_survey(15, 3);
    auto core = make_core();
    auto without = make_core();
    for (const auto &e : sv.events) {
        if (e.kind == Event::kTrajectory && e.traj.window_id == 1) {
            auto v = e.traj;
            v.smoothed = false;
            v.n_samples = 0;
            v.samples.clear();
            // WHEN the void window arrives
            ASSERT_TRUE(core->on_trajectory(v, nullptr));
        } else {
            ASSERT_TRUE(feed(*core, e));
        }
        const bool second = (e.kind == Event::kNav && e.nav.window_id == 1) ||
                            (e.kind == Event::kTrajectory && e.traj.window_id == 1);
        if (!second) {
            ASSERT_TRUE(feed(*without, e));
        }
    }
    // THEN its legs' looks are nowhere (neither folded with the filtered poses
    // nor left provisional): the map is the survey without that leg, and the
    // void window is counted
    EXPECT_EQ(core->counters().trajectory_void, 1);
    EXPECT_EQ(core->provisional_legs(), 0u);
    EXPECT_TRUE(cov_grid_equal(without->live(), core->live()));
    cov_grid_t *all = direct_smoothed_map(*core, sv, 3);
    EXPECT_LT(count_seen(core->live()), count_seen(all)) << "the dropped leg must have seen cells";
    cov_grid_destroy(all);

    // GIVEN the whole survey folded normally
    auto redo = make_core();
    for (const auto &e : sv.events)
        ASSERT_TRUE(feed(*redo, e));
    // WHEN its last window is re-published void (the same surfacing's later
    // fixes reset the filter)
    auto v = sv.events.back().traj;
    ASSERT_EQ(sv.events.back().kind, Event::kTrajectory);
    v.utime += 1000;
    v.smoothed = false;
    v.n_samples = 0;
    v.samples.clear();
    ASSERT_TRUE(redo->on_trajectory(v, nullptr));
    redo->publish_now(nullptr);
    // THEN the fold of that window is undone and nothing replaces it
    cov_grid_t *two = direct_smoothed_map(*redo, sv, 2);
    EXPECT_TRUE(cov_grid_equal(two, redo->live()));
    cov_grid_destroy(two);
}

TEST(MapCore, TurnsAndSonarOffProduceNoLooks) {
    auto core = make_core();
    cov::vehicle_t v{};
    v.utime = 1000000;
    v.mode = cov::vehicle_t::MODE_ON_TRACK;
    ASSERT_TRUE(core->on_vehicle(v));
    cov::sonar_t so{};
    so.utime = 1000001;
    so.on = true;
    so.curve = "cobble-10m";
    ASSERT_TRUE(core->on_sonar(so));
    // GIVEN the vehicle turning at 10 deg/s with the sonar on
    for (int i = 0; i < 100; i++) {
        Pose p{2000000 + i * 200000, 100.0 + 10 * std::sin(i * 0.035),
               75.0 + 10 * std::cos(i * 0.035), i * 0.035, 1.0};
        ASSERT_TRUE(core->on_nav(make_nav(p, 0), nullptr));
    }
    // THEN no cell is looked at
    EXPECT_EQ(count_seen(core->live()), 0u);
    // GIVEN a straight run with the sonar off
    so.utime = 30000000;
    so.on = false;
    ASSERT_TRUE(core->on_sonar(so));
    for (int i = 0; i < 100; i++) {
        Pose p{31000000 + i * 200000, 100.0, 20.0 + 0.3 * i, 0.0, 1.0};
        ASSERT_TRUE(core->on_nav(make_nav(p, 0), nullptr));
    }
    EXPECT_EQ(count_seen(core->live()), 0u);
    // WHEN the sonar comes on on the same straight run
    so.utime = 60000000;
    so.on = true;
    ASSERT_TRUE(core->on_sonar(so));
    for (int i = 0; i < 100; i++) {
        Pose p{61000000 + i * 200000, 100.0, 50.0 + 0.3 * i, 0.0, 1.0};
        ASSERT_TRUE(core->on_nav(make_nav(p, 0), nullptr));
    }
    // THEN it looks
    EXPECT_GT(count_seen(core->live()), 1000u);
}

TEST(MapCore, BadInputIsRejectedCountedAndLeavesTheMapUnchanged) {
    Survey sv = make_survey(15, 1);
    auto core = make_core();
    size_t i = 0;
    for (; i < sv.events.size() / 2; i++)
        ASSERT_TRUE(feed(*core, sv.events[i]));
    cov_grid_t *ref = nullptr;
    ASSERT_EQ(cov_grid_clone(core->live(), &ref), COV_OK);
    cov::nav_t good = sv.events[i].nav;
    ASSERT_EQ(sv.events[i].kind, Event::kNav);
    auto expect_rejected = [&](cov::nav_t m, const char *what) {
        const int64_t before = core->counters().nav_rejected;
        EXPECT_FALSE(core->on_nav(m, nullptr)) << what;
        EXPECT_EQ(core->counters().nav_rejected, before + 1) << what;
        EXPECT_TRUE(cov_grid_equal(ref, core->live())) << what;
    };
    cov::nav_t m = good;
    m.x_m = NAN;
    expect_rejected(m, "NaN x");
    m = good;
    m.heading_rad = INFINITY;
    expect_rejected(m, "inf heading");
    m = good;
    m.pos_cov[1] = m.pos_cov[2] = 10 * m.pos_cov[0];
    expect_rejected(m, "covariance not PSD");
    m = good;
    m.pos_cov[1] = 0.5;
    expect_rejected(m, "covariance not symmetric");
    m = good;
    m.pos_cov[0] = -1;
    expect_rejected(m, "negative variance");
    m = good;
    m.utime = sv.events[i - 1].utime() - 1000000;
    expect_rejected(m, "time backwards");
    m = good;
    m.utime = good.utime + static_cast<int64_t>(2 * 86400e6);
    expect_rejected(m, "far future");
    m = good;
    m.utime = std::numeric_limits<int64_t>::max(); // corrupt: + the jump would overflow
    expect_rejected(m, "INT64_MAX");
    m = good;
    m.utime = std::numeric_limits<int64_t>::min();
    expect_rejected(m, "INT64_MIN");
    cov::sonar_t so{};
    so.utime = good.utime;
    so.on = true;
    so.curve = "no-such-seabed";
    const cov::Input verdict = core->on_sonar(so);
    EXPECT_FALSE(verdict);
    EXPECT_STREQ(verdict.reason, "SONAR curve unknown");
    EXPECT_EQ(core->counters().sonar_rejected, 1);
    cov::nav_trajectory_t tr{};
    tr.utime = good.utime;
    tr.window_id = 0;
    tr.n_samples = 3; // but no samples
    EXPECT_FALSE(core->on_trajectory(tr, nullptr));
    EXPECT_TRUE(cov_grid_equal(ref, core->live()));
    // AND the stream continues normally afterwards, the next status naming
    // the last refusal
    cov::MapCollector sink;
    for (; i < sv.events.size(); i++)
        ASSERT_TRUE(feed(*core, sv.events[i], &sink));
    const cov::MapCollector::Output out = sink.take();
    ASSERT_TRUE(out.has_status);
    EXPECT_EQ(out.status.last_error, "NAV_TRAJECTORY n_samples 3 does not match its samples");
    EXPECT_EQ(core->last_window_id(), 0);
    cov_grid_destroy(ref);
}

TEST(MapCore, ArrivalOrderOfSonarAndVehicleDoesNotChangeTheMap) {
    // GIVEN a survey, and the same survey where every SONAR / VEHICLE message
    // arrives before the NAV that precedes it in time (as over UDP, where the
    // navigation output comes one hop later than the sensor events)
    Survey sv = make_survey(17, 2);
    std::vector<Event> swapped = sv.events;
    for (size_t i = 1; i < swapped.size(); i++)
        if ((swapped[i].kind == Event::kSonar || swapped[i].kind == Event::kVehicle) &&
            swapped[i - 1].kind == Event::kNav)
            std::swap(swapped[i], swapped[i - 1]);
    auto a = make_core(), b = make_core();
    for (const auto &e : sv.events)
        ASSERT_TRUE(feed(*a, e));
    for (const auto &e : swapped)
        ASSERT_TRUE(feed(*b, e));
    // THEN the maps are identical: the state at each NAV's utime is used
    EXPECT_TRUE(cov_grid_equal(a->live(), b->live()));
    EXPECT_GT(grid_mean(a->live()), 0.55);
}

// ---- per-tile repair: versions, the status table, requests -------------------

TEST(MapCore, ATileRewrittenWithTheSameBytesIsNotSentAgain) {
    // GIVEN a folded 2-leg survey whose every publication a mirror received
    Survey sv = make_survey(14, 2);
    auto core = make_core();
    cov::MapCollector sink;
    cov::TileMirror mirror;
    auto deliver = [&]() {
        auto out = sink.take();
        for (const auto &t : out.tiles)
            EXPECT_EQ(mirror.apply(t), cov::TileMirror::Result::kApplied);
        if (out.has_status)
            mirror.check_status(out.status);
        return out;
    };
    for (const auto &e : sv.events) {
        ASSERT_TRUE(feed(*core, e, &sink));
        deliver();
    }
    core->publish_now(&sink);
    deliver();
    ASSERT_TRUE(mirror.exact());
    std::vector<const Event *> trajs;
    for (const auto &e : sv.events)
        if (e.kind == Event::kTrajectory)
            trajs.push_back(&e);
    const int64_t v = core->tile_version(0, 0), unchanged0 = core->counters().tiles_unchanged;
    // WHEN covnav re-publishes the last window with the same smoothed poses:
    // the refold rewrites its tiles with the same bytes
    auto again = trajs.back()->traj;
    again.utime += 1000;
    ASSERT_TRUE(core->on_trajectory(again, &sink));
    core->publish_now(&sink);
    auto out = deliver();
    // THEN no tile is sent, none gets a new version, they are counted, and the
    // mirror is still exact
    EXPECT_TRUE(out.tiles.empty()) << out.tiles.size() << " tiles sent";
    EXPECT_GT(core->counters().tiles_unchanged, unchanged0);
    EXPECT_EQ(core->tile_version(0, 0), v);
    EXPECT_TRUE(mirror.exact());
    EXPECT_TRUE(cov_grid_equal(mirror.grid(), core->live()));
    // WHEN it is re-published moved 5 m east
    auto moved = again;
    moved.utime += 1000;
    for (auto &p : moved.samples)
        p.x_m += 5.0;
    ASSERT_TRUE(core->on_trajectory(moved, &sink));
    core->publish_now(&sink);
    out = deliver();
    // THEN the changed tiles are sent (with this publication's version) and the
    // mirror equals the new map
    EXPECT_FALSE(out.tiles.empty());
    for (const auto &t : out.tiles)
        EXPECT_EQ(t.version, t.publication);
    EXPECT_TRUE(mirror.exact());
    EXPECT_TRUE(cov_grid_equal(mirror.grid(), core->live()));
}

TEST(MapCore, TileVersionsAndTheStatusTableDescribeThePublishedMap) {
    // GIVEN a 2-leg survey
    Survey sv = make_survey(51, 2);
    auto core = make_core();
    cov::MapCollector sink;
    std::map<std::pair<int32_t, int32_t>, int64_t> last_sent; // version of the last copy sent
    int checked = 0;
    for (const auto &e : sv.events) {
        feed(*core, e, &sink);
        auto out = sink.take();
        for (const auto &t : out.tiles) {
            // THEN a tile of a delta publication changed in it: its version is that publication
            if (!t.full) {
                EXPECT_EQ(t.version, t.publication);
            }
            EXPECT_EQ(t.epoch, core->epoch());
            last_sent[{t.tx, t.ty}] = t.version;
        }
        if (!out.has_status)
            continue;
        // THEN the status table lists exactly the tiles sent so far, each at the
        // version of its last copy (unchanged tiles keep theirs)
        std::vector<cov::TileVersion> table;
        std::string err;
        ASSERT_TRUE(cov::decode_tile_table(out.status, &table, &err)) << err;
        EXPECT_EQ(out.status.epoch, core->epoch());
        EXPECT_EQ(out.status.tiles_x, cov_grid_tiles_x(core->live()));
        EXPECT_EQ(out.status.tiles_y, cov_grid_tiles_y(core->live()));
        size_t listed = 0;
        for (const auto &kv : last_sent)
            listed += kv.second > 0;
        ASSERT_EQ(table.size(), listed);
        for (const auto &tv : table) {
            ASSERT_EQ(last_sent[std::make_pair(tv.tx, tv.ty)], tv.version);
            EXPECT_EQ(core->tile_version(tv.tx, tv.ty), tv.version);
        }
        checked++;
    }
    EXPECT_GT(checked, 50);
    EXPECT_GT(core->epoch(), 0);
}

TEST(MapCore, ARepairRequestIsAnsweredWithJustTheNamedTiles) {
    // GIVEN a core after a 1-leg survey, everything published
    Survey sv = make_survey(52, 1);
    auto core = make_core();
    cov::MapCollector sink;
    for (const auto &e : sv.events)
        feed(*core, e, &sink);
    core->publish_now(&sink);
    auto first = sink.take();
    std::vector<std::pair<int32_t, int32_t>> held;
    const int32_t TX = cov_grid_tiles_x(core->live()), TY = cov_grid_tiles_y(core->live());
    for (int32_t ty = 0; ty < TY; ty++)
        for (int32_t tx = 0; tx < TX; tx++)
            if (core->tile_version(tx, ty) > 0)
                held.emplace_back(tx, ty);
    ASSERT_GT(held.size(), 3u);
    // WHEN a mirror names two unchanged tiles, an untouched one, one twice and one out of range
    cov::coverage_resync_t r{};
    r.epoch = core->epoch();
    r.tiles_x = TX;
    r.tiles = {held[0].second * TX + held[0].first, held[2].second * TX + held[2].first,
               held[2].second * TX + held[2].first, TX * TY - 1, TX * TY + 5};
    std::sort(r.tiles.begin(), r.tiles.end());
    r.n_tiles = static_cast<int32_t>(r.tiles.size());
    r.requester = "test";
    ASSERT_EQ(core->tile_version(TX - 1, TY - 1), 0);
    EXPECT_EQ(core->on_resync(r), 3);
    core->publish_now(&sink);
    auto out = sink.take();
    // THEN the answer carries the two tiles (not the all-ones one), at their versions, not full
    ASSERT_EQ(out.tiles.size(), 2u);
    for (const auto &t : out.tiles) {
        EXPECT_FALSE(t.full);
        EXPECT_EQ(t.version, core->tile_version(t.tx, t.ty));
        EXPECT_LT(t.version, t.publication);
        EXPECT_TRUE((t.tx == held[0].first && t.ty == held[0].second) ||
                    (t.tx == held[2].first && t.ty == held[2].second));
    }
    EXPECT_EQ(core->counters().tiles_resent, 2);
    // WHEN the next publication comes THEN the requests are not repeated
    core->publish_now(&sink);
    EXPECT_TRUE(sink.take().tiles.empty());
    // WHEN a request is of another epoch (or full) THEN the whole map is republished
    r.epoch = core->epoch() - 1;
    EXPECT_EQ(core->on_resync(r), -1);
    core->publish_now(&sink);
    auto full = sink.take();
    ASSERT_EQ(full.tiles.size(), cov_grid_tiles_allocated(core->live()));
    EXPECT_TRUE(full.tiles.front().full);
    EXPECT_EQ(core->counters().resync_full, 1);
    EXPECT_EQ(core->counters().resync_requests, 2);
    (void)first;
}

namespace {

// The survey's messages with window k's NAV_TRAJECTORY moved to after the
// 200th NAV of leg k+1 (the last ones at the end): folds with legs open.
std::vector<Event> late_windows(const Survey &sv) {
    std::vector<Event> order, late;
    int leg_navs = 0;
    for (const auto &e : sv.events) {
        if (e.kind == Event::kTrajectory) {
            late.push_back(e);
            leg_navs = 0;
            continue;
        }
        order.push_back(e);
        if (e.kind == Event::kNav && ++leg_navs == 200 && !late.empty()) {
            order.push_back(late.front());
            late.erase(late.begin());
        }
    }
    order.insert(order.end(), late.begin(), late.end());
    return order;
}

// late_windows, then the last window re-published twice, once moved 4 m east
// (a redo from the undo journal).
std::vector<Event> late_windows_redone(const Survey &sv) {
    std::vector<Event> order = late_windows(sv);
    Event again = order.back();
    again.traj.utime += 1000;
    order.push_back(again);
    for (auto &p : again.traj.samples)
        p.x_m += 4.0;
    again.traj.utime += 1000;
    order.push_back(again);
    return order;
}

} // namespace

TEST(MapCore, IncrementalStateEqualsAFromScratchRecomputationAfterEveryMessage) {
    // GIVEN a 4-leg survey whose smoothed windows arrive late: window k's
    // NAV_TRAJECTORY after half of leg k+1 has been mapped provisionally (the
    // fold must keep the later window's looks), then the last window
    // re-published twice, once moved 4 m east (a redo from the undo journal)
    Survey sv = make_survey(21, 4, 5.0, 0.12);
    const std::vector<Event> order = late_windows_redone(sv);
    ASSERT_EQ(order.size(), sv.events.size() + 2);
    // WHEN it is fed message by message, publishing every 2 s of message time
    cov::MapConfig cfg = small_config();
    cfg.publish_period_s = 2.0;
    auto core = make_core(cfg);
    cov::MapCollector sink;
    size_t folds_with_open_legs = 0, publications = 0;
    for (size_t i = 0; i < order.size(); i++) {
        const bool traj = order[i].kind == Event::kTrajectory;
        if (traj && core->provisional_legs() > 0)
            folds_with_open_legs++;
        ASSERT_TRUE(feed(*core, order[i], &sink)) << i;
        auto out = sink.take();
        publications += out.has_status;
        // THEN what the core keeps incrementally equals a recomputation from
        // scratch (after every fold and publication, and every 25th message)
        std::string why;
        if (traj || out.has_status || i % 25 == 0) {
            ASSERT_TRUE(core->self_check(&why)) << "after message " << i << ": " << why;
        }
        if (out.has_status) {
            cov_criteria_t full{};
            cov_criteria_eval(core->live(), core->region(), &core->objective(), &full);
            ASSERT_EQ(out.status.mean_confidence, full.mean) << i;
            ASSERT_EQ(out.status.frac16, full.frac16) << i;
            ASSERT_EQ(out.status.cells_seen, static_cast<int64_t>(full.cells_seen)) << i;
        }
    }
    // AND after the held re-publication is folded (publish_now) the map is the
    // one of a core that saw only the moved version of the last window
    EXPECT_GE(core->counters().redo_deferred, 1);
    core->publish_now(&sink);
    std::string why;
    ASSERT_TRUE(core->self_check(&why)) << why;
    auto other = make_core(cfg);
    const Event &again = order.back(); // the moved version
    for (size_t i = 0; i + 2 < order.size(); i++) {
        const bool last_window =
            order[i].kind == Event::kTrajectory && order[i].traj.window_id == again.traj.window_id;
        if (last_window)
            ASSERT_TRUE(other->on_trajectory(again.traj, nullptr));
        else
            ASSERT_TRUE(feed(*other, order[i]));
    }
    other->publish_now(nullptr);
    EXPECT_EQ(cov_grid_equal(other->live(), core->live()), 1);
    // AND the fixture did exercise the cases: folds with later legs open, and publications
    EXPECT_GE(folds_with_open_legs, 3u);
    EXPECT_GT(publications, 50u);
    EXPECT_GT(core->criteria().cells_seen, 5000u);
}

namespace {

// The bytes of a message as LCM encodes it (equal messages, equal bytes).
template <class T> std::vector<uint8_t> encoded(const T &m) {
    std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
    m.encode(b.data(), 0, static_cast<int>(b.size()));
    return b;
}

} // namespace

TEST(MapCore, ColdTilesLeaveTheMapAndEveryPublicationUnchanged) {
    // GIVEN a 4-leg survey with late windows and the last one redone (from an
    // undo journal that the cold core keeps compressed), a core without cold
    // tiles and one whose tiles go cold after 5 s of message time, with a
    // 2-tile read cache
    Survey sv = make_survey(21, 4, 5.0, 0.12);
    const std::vector<Event> order = late_windows_redone(sv);
    cov::MapConfig hot_cfg = small_config(), cold_cfg = small_config();
    hot_cfg.publish_period_s = cold_cfg.publish_period_s = 2.0;
    cold_cfg.cold_after_s = 5.0;
    cold_cfg.cold_cache_tiles = 2;
    auto hot = make_core(hot_cfg), cold = make_core(cold_cfg);
    cov::MapCollector hot_sink, cold_sink;
    size_t most_cold = 0, statuses = 0;
    // WHEN both are fed the survey message by message, then publish at once
    // (the last redo is held for the next publication)
    for (size_t i = 0; i <= order.size(); i++) {
        if (i < order.size()) {
            ASSERT_TRUE(feed(*hot, order[i], &hot_sink)) << i;
            ASSERT_TRUE(feed(*cold, order[i], &cold_sink)) << i;
        } else {
            hot->publish_now(&hot_sink);
            cold->publish_now(&cold_sink);
        }
        auto a = hot_sink.take(), b = cold_sink.take();
        // THEN every tile published is the same message, and every status
        // but for its memory_bytes
        ASSERT_EQ(a.tiles.size(), b.tiles.size()) << "message " << i;
        for (size_t t = 0; t < a.tiles.size(); t++)
            ASSERT_EQ(encoded(a.tiles[t]), encoded(b.tiles[t])) << "message " << i << " tile " << t;
        ASSERT_EQ(a.has_status, b.has_status) << i;
        if (a.has_status) {
            statuses++;
            b.status.memory_bytes = a.status.memory_bytes;
            ASSERT_EQ(encoded(a.status), encoded(b.status)) << "status at message " << i;
        }
        most_cold = std::max(most_cold, cov_grid_tiles_cold(cold->base()));
    }
    // AND the maps are equal, the cold core's bookkeeping checks out, and
    // tiles did go cold (so the test compared something)
    EXPECT_TRUE(cov_grid_equal(hot->live(), cold->live()));
    EXPECT_TRUE(cov_grid_equal(hot->base(), cold->base()));
    std::string why;
    EXPECT_TRUE(cold->self_check(&why)) << why;
    EXPECT_GT(most_cold, 10u);
    EXPECT_GT(statuses, 10u);
    EXPECT_LT(cold->memory_bytes(), hot->memory_bytes());
    // AND the redos went through the journal (a redo's fold is journalled
    // too), which the cold core keeps in fewer bytes
    EXPECT_EQ(cold->counters().redo_deferred, hot->counters().redo_deferred);
    EXPECT_GE(cold->counters().redo_deferred, 1);
    EXPECT_GT(hot->undo_bytes(), 0u);
    EXPECT_LT(cold->undo_bytes(), hot->undo_bytes() / 2);
}

TEST(MapCore, LooksAppliedAtEachReadGiveTheSameMapsAndPublicationsAsAtEachNav) {
    // GIVEN a 4-leg survey whose windows arrive late (folds with legs open),
    // one core read after every message (live() applies each NAV's growth at
    // once) and one read only by its publications and folds
    Survey sv = make_survey(21, 4, 5.0, 0.12);
    const std::vector<Event> order = late_windows(sv);
    cov::MapConfig cfg = small_config();
    cfg.publish_period_s = 2.0;
    auto eager = make_core(cfg), lazy = make_core(cfg);
    cov::MapCollector eager_sink, lazy_sink;
    size_t statuses = 0, tiles = 0;
    // WHEN both are fed the survey message by message
    for (size_t i = 0; i < order.size(); i++) {
        ASSERT_TRUE(feed(*eager, order[i], &eager_sink)) << i;
        ASSERT_TRUE(feed(*lazy, order[i], &lazy_sink)) << i;
        ASSERT_NE(eager->live(), nullptr);
        auto a = eager_sink.take(), b = lazy_sink.take();
        // THEN every tile published and every status are the same message
        ASSERT_EQ(a.tiles.size(), b.tiles.size()) << "message " << i;
        for (size_t t = 0; t < a.tiles.size(); t++)
            ASSERT_EQ(encoded(a.tiles[t]), encoded(b.tiles[t])) << "message " << i << " tile " << t;
        tiles += a.tiles.size();
        ASSERT_EQ(a.has_status, b.has_status) << i;
        if (a.has_status) {
            statuses++;
            ASSERT_EQ(encoded(a.status), encoded(b.status)) << "status at message " << i;
        }
    }
    // AND the maps are equal and the lazy core's bookkeeping checks out
    EXPECT_EQ(cov_grid_equal(eager->live(), lazy->live()), 1);
    std::string why;
    EXPECT_TRUE(lazy->self_check(&why)) << why;
    EXPECT_GT(statuses, 50u);
    EXPECT_GT(tiles, 200u);
}
