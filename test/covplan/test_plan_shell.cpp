// The covplan shell over memq://: fed covmap's COVERAGE_TILE stream plus the
// VEHICLE / NAV / NAV_TRAJECTORY events it decides exactly as PlanCore fed the
// map directly, at the same points (start, and after each track once the
// smoothed window is folded); a lost tile makes it request a resync and it
// does not decide on the stale mirror until the full batch arrived.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include "cov/wire/lcm_convert.hpp"
#include "map_fixture.hpp"
#include "map_shell.hpp"
#include "plan_shell.hpp"

using namespace covtest;

namespace {

/// The fixture's survey with the helm's EVENT_TRACK_FINISHED at the end of
/// each leg (at its last pose, so the leg's window ends at or after it), as
/// covsim publishes before surfacing.
std::vector<Event> survey_events(uint64_t seed, int legs) {
    Survey sv = make_survey(seed, legs);
    std::vector<Event> out;
    int64_t last_nav = 0;
    int leg = 0;
    for (const auto &e : sv.events) {
        if (e.kind == Event::kSonar && !e.sonar.on) {
            Event fin{};
            fin.kind = Event::kVehicle;
            fin.vehicle.utime = last_nav;
            fin.vehicle.event = cov::vehicle_t::EVENT_TRACK_FINISHED;
            fin.vehicle.mode = cov::vehicle_t::MODE_ON_TRACK;
            fin.vehicle.track_id = leg++;
            out.push_back(fin);
        }
        if (e.kind == Event::kNav)
            last_nav = e.nav.utime;
        out.push_back(e);
    }
    return out;
}

void publish(lcm::LCM &lcm, const Event &e) {
    switch (e.kind) {
    case Event::kNav:
        lcm.publish("NAV", &e.nav);
        break;
    case Event::kSonar:
        lcm.publish("SONAR", &e.sonar);
        break;
    case Event::kVehicle:
        lcm.publish("VEHICLE", &e.vehicle);
        break;
    case Event::kTrajectory:
        lcm.publish("NAV_TRAJECTORY", &e.traj);
        break;
    }
}

void drain(lcm::LCM &lcm) {
    while (lcm.handleTimeout(0) > 0) {
    }
}

std::vector<cov_pose_sample_t> samples_of(const cov::nav_trajectory_t &m) {
    return cov::from_lcm(m).samples;
}

cov::PlanConfig plan_config(cov::PlannerKind kind) {
    cov::PlanConfig c;
    c.planner = kind;
    c.workspace_xy_m = small_config().workspace_xy_m;
    c.max_tracks = 3; // the survey has 3 legs: the 4th decision says done
    return c;
}

std::unique_ptr<cov::PlanCore> make_plan(cov::PlannerKind kind) {
    auto p = cov::PlanCore::create(plan_config(kind));
    EXPECT_TRUE(p);
    return p;
}

/// What the shell put on the wire.
struct Wire {
    std::vector<cov::track_t> tracks;
    std::vector<cov::mission_t> missions;
    int resyncs = 0;
    void on_track(const lcm::ReceiveBuffer *, const std::string &, const cov::track_t *m) {
        tracks.push_back(*m);
    }
    void on_mission(const lcm::ReceiveBuffer *, const std::string &, const cov::mission_t *m) {
        missions.push_back(*m);
    }
    void on_resync(const lcm::ReceiveBuffer *, const std::string &) { resyncs++; }
    void subscribe(lcm::LCM &lcm) {
        lcm.subscribe("TRACK", &Wire::on_track, this);
        lcm.subscribe("MISSION", &Wire::on_mission, this);
        lcm.subscribe("COVERAGE_RESYNC", &Wire::on_resync, this);
    }
};

/// The direct path: PlanCore decides on the map core's own grid at the points
/// covmission decides (start; after each track, on the folded window).
struct Direct {
    std::unique_ptr<cov::MapCore> map = make_core();
    cov::MapCollector out; ///< the map core's outputs
    std::unique_ptr<cov::PlanCore> plan;
    std::vector<cov::PlanDecision> decisions;
    bool started = false, after_track = false;
    int64_t finished = 0;
    double nx = 0, ny = 0;
    explicit Direct(cov::PlannerKind k) : plan(make_plan(k)) {}
    void decide(const std::vector<cov_pose_sample_t> *traj) {
        if (traj)
            plan->observe_trajectory(*traj);
        decisions.push_back(plan->decide(map->live(), nx, ny));
    }
    /// Feed one event; returns true if a decision is now due.
    bool feed_event(const Event &e, bool decide_now = true) {
        feed(*map, e, &out);
        bool due = false;
        if (e.kind == Event::kNav) {
            nx = e.nav.x_m;
            ny = e.nav.y_m;
            if (!started) {
                started = true;
                if (decide_now)
                    decide(nullptr);
                due = true;
            }
        }
        if (e.kind == Event::kVehicle && e.vehicle.event == cov::vehicle_t::EVENT_TRACK_FINISHED) {
            after_track = true;
            finished = e.vehicle.utime;
        }
        if (e.kind == Event::kTrajectory && after_track && e.traj.window_end_utime >= finished) {
            after_track = false;
            if (decide_now) {
                auto s = samples_of(e.traj);
                decide(&s);
            }
            due = true;
        }
        return due;
    }
};

void expect_same(const cov::PlanDecision &a, const cov::PlanDecision &b, size_t i) {
    SCOPED_TRACE("decision " + std::to_string(i));
    EXPECT_EQ(a.done, b.done);
    EXPECT_EQ(a.track_index, b.track_index);
    EXPECT_EQ(a.offset_m, b.offset_m);
    EXPECT_EQ(a.start_x_m, b.start_x_m);
    EXPECT_EQ(a.start_y_m, b.start_y_m);
    EXPECT_EQ(a.end_x_m, b.end_x_m);
    EXPECT_EQ(a.end_y_m, b.end_y_m);
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(a.benefit_bits, b.benefit_bits);
    EXPECT_EQ(a.criteria.mean, b.criteria.mean);
    EXPECT_EQ(a.confident_mean, b.confident_mean);
}

class PlanShellOverMemq : public ::testing::TestWithParam<cov::PlannerKind> {};

TEST_P(PlanShellOverMemq, DecidesAsThePlannerFedTheMapDirectly) {
    // GIVEN covmap's shell and covplan's shell on one memq:// bus, and beside
    // them a map core + planner core fed the same events directly
    lcm::LCM lcm("memq://");
    ASSERT_TRUE(lcm.good());
    cov::MapShell map_shell(&lcm, make_core(), cov::MapChannels(), "");
    cov::PlanShell shell(&lcm, make_plan(GetParam()), cov::PlanChannels());
    Wire wire;
    wire.subscribe(lcm);
    Direct direct(GetParam());

    // WHEN a seeded 3-leg survey with its helm events is published
    for (const Event &e : survey_events(7, 3)) {
        publish(lcm, e);
        drain(lcm);
        direct.feed_event(e);
        (void)direct.out.take();
    }

    // THEN the shell took the same decisions, at the same points, as the
    // planner fed covmap's map directly: start + one per leg, the last done
    ASSERT_EQ(direct.decisions.size(), 4u);
    ASSERT_EQ(shell.decisions().size(), direct.decisions.size());
    for (size_t i = 0; i < direct.decisions.size(); i++)
        expect_same(shell.decisions()[i], direct.decisions[i], i);
    // (adaptive stops at max_tracks = 3; the baselines fly their fixed leg list)
    const bool adaptive = GetParam() == cov::PlannerKind::kAdaptive;
    EXPECT_EQ(direct.decisions.back().done, adaptive);
    EXPECT_EQ(shell.done(), adaptive);
    // AND its mirror is covmap's map, bit for bit, and never needed a resync
    ASSERT_TRUE(shell.mirror().grid());
    EXPECT_TRUE(cov_grid_equal(shell.mirror().grid(), map_shell.core().live()));
    EXPECT_EQ(shell.counters().resync_requests, 0);
    EXPECT_EQ(wire.resyncs, 0);
    EXPECT_EQ(shell.counters().tile_gaps, 0);
    // AND on the wire: TRACK ids 0, 1, 2, ... (-1 once done), one MISSION per
    // decision with the criteria of the map decided on and a measured time
    ASSERT_EQ(wire.tracks.size(), 4u);
    ASSERT_EQ(wire.missions.size(), 4u);
    for (size_t i = 0; i < 4; i++) {
        const cov::PlanDecision &d = direct.decisions[i];
        EXPECT_EQ(wire.tracks[i].track_id, d.done ? -1 : static_cast<int64_t>(i));
        EXPECT_EQ(wire.tracks[i].start_x_m, d.done ? 0.0 : d.start_x_m);
        EXPECT_EQ(wire.tracks[i].end_y_m, d.done ? 0.0 : d.end_y_m);
        EXPECT_EQ(wire.tracks[i].reason, d.reason);
        EXPECT_EQ(wire.missions[i].mean_confidence, d.criteria.mean);
        EXPECT_EQ(wire.missions[i].offset_m, d.offset_m);
        EXPECT_GE(wire.missions[i].decision_ms, 0.0);
        EXPECT_EQ(wire.missions[i].done, d.done);
        EXPECT_EQ(wire.missions[i].state,
                  d.done ? cov::mission_t::STATE_DONE : cov::mission_t::STATE_TRACKING);
        EXPECT_EQ(wire.missions[i].tracks_done, static_cast<int32_t>(d.done ? i : i + 1));
    }
}

INSTANTIATE_TEST_SUITE_P(Planners, PlanShellOverMemq,
                         ::testing::Values(cov::PlannerKind::kAdaptive,
                                           cov::PlannerKind::kLawnmower,
                                           cov::PlannerKind::kOverlap),
                         [](const ::testing::TestParamInfo<cov::PlannerKind> &i) {
                             return std::string(cov::planner_name(i.param));
                         });

/// Where in a batch the lost tile is: the first (the next tile shows a seq
/// gap) or the last (only COVERAGE_STATUS.tile_seq_next shows it).
enum class Lost { kFirstOfBatch, kLastOfBatch };

class PlanShellLostTile : public ::testing::TestWithParam<Lost> {};

TEST_P(PlanShellLostTile, RequestsAResyncAndDoesNotDecideOnTheStaleMirror) {
    // GIVEN covplan's shell on memq:// fed by hand from a map core, so that a
    // tile can be lost and the resync request left unanswered for a while
    lcm::LCM lcm("memq://");
    ASSERT_TRUE(lcm.good());
    cov::PlanShell shell(&lcm, make_plan(cov::PlannerKind::kAdaptive), cov::PlanChannels());
    Wire wire;
    wire.subscribe(lcm);
    Direct direct(cov::PlannerKind::kAdaptive);
    bool dropped = false;
    int32_t lost_tx = -1, lost_ty = -1;
    auto publish_map = [&](bool may_drop) {
        cov::MapCollector::Output out = direct.out.take();
        const size_t lose = GetParam() == Lost::kFirstOfBatch ? 0 : out.tiles.size() - 1;
        for (size_t i = 0; i < out.tiles.size(); i++) {
            const cov::coverage_tile_t &t = out.tiles[i];
            if (may_drop && !dropped && out.tiles.size() >= 2 && !t.full && i == lose) {
                dropped = true; // lost on the way
                lost_tx = t.tx;
                lost_ty = t.ty;
                continue;
            }
            // and every later version of that tile, until covmap answers the request
            if (may_drop && dropped && t.tx == lost_tx && t.ty == lost_ty)
                continue;
            lcm.publish("COVERAGE_TILE", &out.tiles[i]);
        }
        if (out.has_status)
            lcm.publish("COVERAGE_STATUS", &out.status);
        drain(lcm);
    };
    const std::vector<Event> events = survey_events(11, 2);
    std::vector<cov_pose_sample_t> leg0_traj;
    size_t i = 0;
    // WHEN the first leg is flown and one tile of its coverage is lost
    for (; i < events.size(); i++) {
        const Event &e = events[i];
        if (e.kind != Event::kSonar)
            publish(lcm, e);
        drain(lcm);
        const bool due = direct.feed_event(e, /*decide_now=*/false);
        if (due && direct.decisions.empty())
            direct.decide(nullptr); // the start decision
        publish_map(/*may_drop=*/!direct.decisions.empty());
        if (e.kind == Event::kTrajectory && due) { // leg 0's window is folded
            leg0_traj = samples_of(e.traj);
            i++;
            break;
        }
    }
    ASSERT_TRUE(dropped);
    // THEN the shell asked for a resync
    EXPECT_GE(wire.resyncs, 1);
    EXPECT_GE(shell.counters().resync_requests, 1);
    EXPECT_TRUE(shell.mirror().needs_resync());
    // AND although leg 0's window was folded, it took no decision on the
    // stale mirror (only the start decision) and waits
    ASSERT_EQ(shell.decisions().size(), 1u);
    expect_same(shell.decisions()[0], direct.decisions[0], 0);
    EXPECT_EQ(wire.tracks.size(), 1u);
    EXPECT_TRUE(shell.awaiting());
    // AND more statuses of the same (still out-of-sync) mirror change nothing
    direct.map->publish_now(&direct.out);
    publish_map(false);
    EXPECT_EQ(shell.decisions().size(), 1u);

    // WHEN covmap answers the request with a full batch
    direct.map->request_resync();
    direct.map->publish_now(&direct.out);
    publish_map(false);
    // THEN the mirror is exact again and the shell decides on it exactly as
    // the planner fed the map directly
    EXPECT_FALSE(shell.mirror().needs_resync());
    EXPECT_TRUE(cov_grid_equal(shell.mirror().grid(), direct.map->live()));
    direct.decide(&leg0_traj);
    ASSERT_EQ(shell.decisions().size(), 2u);
    expect_same(shell.decisions()[1], direct.decisions[1], 1);
    ASSERT_EQ(wire.tracks.size(), 2u);
    EXPECT_EQ(wire.tracks[1].track_id, 1);
    EXPECT_EQ(shell.counters().resyncs_completed, 1);
}

INSTANTIATE_TEST_SUITE_P(Where, PlanShellLostTile,
                         ::testing::Values(Lost::kFirstOfBatch, Lost::kLastOfBatch),
                         [](const ::testing::TestParamInfo<Lost> &i) {
                             return std::string(i.param == Lost::kFirstOfBatch ? "FirstOfBatch"
                                                                               : "LastOfBatch");
                         });

TEST(PlanShellTick, RepeatsAnUnansweredResyncAndHeartbeatsMission) {
    // GIVEN a shell that saw a COVERAGE_STATUS but no tile (it started late)
    lcm::LCM lcm("memq://");
    ASSERT_TRUE(lcm.good());
    cov::PlanShell shell(&lcm, make_plan(cov::PlannerKind::kLawnmower), cov::PlanChannels());
    Wire wire;
    wire.subscribe(lcm);
    cov::coverage_status_t st{};
    st.utime = 1700000000000000;
    st.tile_seq_next = 42;
    lcm.publish("COVERAGE_STATUS", &st);
    drain(lcm);
    // THEN it asked for the whole map once
    EXPECT_EQ(wire.resyncs, 1);
    // WHEN 5 s of ticks pass with no answer
    for (int64_t t = 0; t <= 5000000; t += 100000) {
        shell.tick(t);
        drain(lcm);
    }
    // THEN it repeated the request every 2 s and sent a MISSION heartbeat every
    // second, in state WAITING, without deciding anything
    EXPECT_EQ(wire.resyncs, 3);
    EXPECT_EQ(wire.missions.size(), 6u);
    for (const auto &m : wire.missions)
        EXPECT_EQ(m.state, cov::mission_t::STATE_WAITING);
    EXPECT_TRUE(wire.tracks.empty());
    EXPECT_TRUE(shell.decisions().empty());
}

} // namespace
