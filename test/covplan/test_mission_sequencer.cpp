// test_mission_sequencer.cpp - MissionSequencer: when the planner decides (the
// rule covplan, covmission and covreplay share), through its public header.
#include <gtest/gtest.h>

#include <string>

#include "cov/common/toml_table.hpp"
#include "mission_sequencer.hpp"
#include "plan_config.hpp"

namespace cov {
namespace {

constexpr int64_t kT0 = 1700000000000000; // a plausible epoch utime, us
constexpr int64_t kS = 1000000;           // one second, us
const MirrorState kExact{true, 0};

PlanDecision track_decision(double offset_m) {
    PlanDecision d;
    d.offset_m = offset_m;
    d.start_x_m = d.end_x_m = offset_m;
    d.start_y_m = -20;
    d.end_y_m = 100;
    d.reason = "test track";
    d.criteria.mean = 0.25;
    return d;
}

VehicleSample vehicle(int64_t utime, VehicleEvent ev, int64_t track_id) {
    VehicleSample v;
    v.utime = utime;
    v.event = ev;
    v.track_id = track_id;
    return v;
}

TrajectoryWindow window(int64_t utime, int64_t id, int64_t start, int64_t end) {
    TrajectoryWindow w;
    w.utime = utime;
    w.window_id = id;
    w.window_start_utime = start;
    w.window_end_utime = end;
    w.samples.push_back({start, 1.0, 2.0, 0.0, 4.0, 0.5, 9.0});
    w.samples.push_back({end, 1.5, 3.0, 0.0, 0.25, 0.0, 0.25});
    return w;
}

/// A sequencer past its start decision with track 0 commanded at kT0, and the
/// map's last folded window 3.
struct Flying : public ::testing::Test {
    MissionSequencer seq{SequencerConfig(), PlanConfig()};
    void SetUp() override {
        seq.on_status({kT0, 3});
        seq.on_start(kT0);
        const SeqStep s = seq.next(kExact);
        ASSERT_EQ(s.action, SeqAction::kDecide);
        seq.decided(track_decision(10), s.utime);
        ASSERT_EQ(seq.track_id(), 0);
    }
    /// Track 0 finished at `utime`.
    void finish(int64_t utime) {
        ASSERT_TRUE(seq.on_vehicle(vehicle(utime, VehicleEvent::kTrackFinished, 0)));
    }
};

TEST(MissionSequencerStart, DecidesOnceTheVehicleIsReadyAndAStatusWasSeen) {
    // GIVEN a new sequencer
    MissionSequencer seq{SequencerConfig(), PlanConfig()};
    // WHEN only a status arrives THEN it waits (the vehicle is not ready)
    seq.on_status({kT0 + 2 * kS, -1});
    EXPECT_EQ(seq.next(kExact).action, SeqAction::kWait);
    // WHEN the vehicle is ready at an earlier time
    seq.on_start(kT0);
    // THEN it decides now, stamped with the newest evidence (the status), and
    // without a window to observe
    const SeqStep s = seq.next(kExact);
    EXPECT_EQ(s.action, SeqAction::kDecide);
    EXPECT_EQ(s.utime, kT0 + 2 * kS);
    EXPECT_FALSE(s.observe_window);
}

TEST_F(Flying, DecidesOnceTheWindowOfTheFinishedTrackIsFolded) {
    // GIVEN track 0 finished at kT0 + 600 s
    const int64_t fin = kT0 + 600 * kS;
    finish(fin);
    EXPECT_EQ(seq.next(kExact).action, SeqAction::kWait);
    // WHEN a window ending before the track's end arrives THEN it arms nothing
    ASSERT_TRUE(seq.on_trajectory(window(fin - 10 * kS, 4, fin - 100 * kS, fin - 10 * kS)));
    EXPECT_TRUE(seq.after_track());
    // WHEN the window reaching past the end arrives, but covmap has not folded it
    ASSERT_TRUE(seq.on_trajectory(window(fin + 30 * kS, 5, fin - 500 * kS, fin + 30 * kS)));
    // THEN it waits for the map
    EXPECT_EQ(seq.next(kExact).action, SeqAction::kWait);
    EXPECT_TRUE(seq.awaiting_map());
    // WHEN a status reports window 5 folded
    seq.on_status({fin + 30 * kS, 5});
    // THEN it decides at the window's time and the drift model observes that window
    const SeqStep s = seq.next(kExact);
    ASSERT_EQ(s.action, SeqAction::kDecide);
    EXPECT_EQ(s.utime, fin + 30 * kS);
    EXPECT_TRUE(s.observe_window);
    ASSERT_EQ(seq.window().size(), 2u);
    EXPECT_EQ(seq.window()[1].utime, fin + 30 * kS);
    // AND the decision is the next track, id 1, second of the mission
    const SeqDecision out = seq.decided(track_decision(20), s.utime);
    EXPECT_EQ(out.track.track_id, 1);
    EXPECT_EQ(out.mission.track_id, 1);
    EXPECT_EQ(out.mission.tracks_done, 2);
    EXPECT_EQ(out.mission.state, MissionState::kTracking);
    EXPECT_EQ(out.mission.utime, fin + 30 * kS);
    EXPECT_EQ(seq.next(kExact).action, SeqAction::kWait);
}

TEST_F(Flying, WaitsAndRequestsTilesWhileTheMirrorIsNotExact) {
    // GIVEN a decision due (track 0 finished, its window folded)
    const int64_t fin = kT0 + 300 * kS;
    finish(fin);
    seq.on_trajectory(window(fin + 5 * kS, 4, fin - 200 * kS, fin + 5 * kS));
    seq.on_status({fin + 5 * kS, 4});
    // WHEN the mirror lacks 7 tiles THEN it asks for them instead of deciding
    const SeqStep r = seq.next({false, 7});
    EXPECT_EQ(r.action, SeqAction::kRequestTiles);
    EXPECT_EQ(r.missing_tiles, 7);
    // WHEN the status of the repair makes the mirror exact, later
    seq.on_status({fin + 8 * kS, 4});
    // THEN it decides, stamped with that status
    const SeqStep s = seq.next(kExact);
    EXPECT_EQ(s.action, SeqAction::kDecide);
    EXPECT_EQ(s.utime, fin + 8 * kS);
}

TEST_F(Flying, WithoutAWindowDecidesOnlyAfterTheTimeoutOfVehicleTime) {
    // GIVEN track 0 finished and no window ever comes (every fix refused)
    const int64_t fin = kT0 + 900 * kS;
    finish(fin);
    // WHEN VEHICLE time reaches 59.9 s after the end THEN it still waits
    ASSERT_TRUE(seq.on_vehicle(vehicle(fin + 59900000, VehicleEvent::kNone, 0)));
    EXPECT_EQ(seq.next(kExact).action, SeqAction::kWait);
    EXPECT_TRUE(seq.after_track());
    // WHEN it reaches 60.1 s THEN it decides on the map as it is, at that time
    ASSERT_TRUE(seq.on_vehicle(vehicle(fin + 60100000, VehicleEvent::kNone, 0)));
    const SeqStep s = seq.next(kExact);
    EXPECT_EQ(s.action, SeqAction::kDecide);
    EXPECT_EQ(s.utime, fin + 60100000);
    EXPECT_EQ(seq.counters().timeouts, 1);
}

TEST(MissionSequencerTimeout, IsTheConfiguredOne) {
    // GIVEN a sequencer configured with a 10 s timeout, track 0 finished
    SequencerConfig c;
    c.no_window_timeout_us = 10 * kS;
    MissionSequencer s10{c, PlanConfig()};
    s10.on_status({kT0, -1});
    s10.on_start(kT0);
    s10.decided(track_decision(10), s10.next(kExact).utime);
    s10.on_vehicle(vehicle(kT0 + kS, VehicleEvent::kTrackFinished, 0));
    // WHEN 10.5 s of VEHICLE time pass THEN it decides (60 s would still wait)
    s10.on_vehicle(vehicle(kT0 + 11500000, VehicleEvent::kNone, 0));
    EXPECT_EQ(s10.next(kExact).action, SeqAction::kDecide);
}

TEST_F(Flying, TheEndOfAnotherTrackArmsNothing) {
    // GIVEN track 0 commanded WHEN VEHICLE reports track 7 finished
    ASSERT_TRUE(seq.on_vehicle(vehicle(kT0 + kS, VehicleEvent::kTrackFinished, 7)));
    // THEN no wait for a window starts, and no timeout follows
    EXPECT_FALSE(seq.after_track());
    seq.on_vehicle(vehicle(kT0 + 100 * kS, VehicleEvent::kNone, 0));
    EXPECT_EQ(seq.next(kExact).action, SeqAction::kWait);
}

TEST_F(Flying, RefusedInputLeavesTheStateUnchanged) {
    // GIVEN track 0 finished at kT0 + 50 s
    finish(kT0 + 50 * kS);
    // WHEN a window that ends before it starts arrives THEN refused, nothing armed
    const Input bad = seq.on_trajectory(window(kT0 + 60 * kS, 4, kT0 + 60 * kS, kT0));
    EXPECT_FALSE(bad);
    EXPECT_STRNE(bad.reason, "");
    EXPECT_TRUE(seq.after_track());
    // WHEN VEHICLE time goes backwards THEN refused and counted
    EXPECT_FALSE(seq.on_vehicle(vehicle(kT0 + 10 * kS, VehicleEvent::kNone, 0)));
    EXPECT_EQ(seq.counters().refused, 2);
}

TEST_F(Flying, ADoneDecisionEndsTheMissionAndCancelsTheTrack) {
    // GIVEN a decision due after track 0
    finish(kT0 + 100 * kS);
    seq.on_trajectory(window(kT0 + 110 * kS, 4, kT0, kT0 + 110 * kS));
    seq.on_status({kT0 + 110 * kS, 4});
    const SeqStep s = seq.next(kExact);
    ASSERT_EQ(s.action, SeqAction::kDecide);
    // WHEN the planner says done
    PlanDecision d;
    d.done = true;
    d.reason = "objective met";
    const SeqDecision out = seq.decided(d, s.utime);
    // THEN MISSION says DONE with no track, TRACK cancels (-1), and nothing follows
    EXPECT_TRUE(out.mission.done);
    EXPECT_EQ(out.mission.state, MissionState::kDone);
    EXPECT_EQ(out.mission.track_id, -1);
    EXPECT_EQ(out.mission.tracks_done, 1);
    EXPECT_EQ(out.track.track_id, -1);
    EXPECT_EQ(seq.next(kExact).action, SeqAction::kDone);
}

TEST(MissionSequencerConfig, TimeoutComesFromPlanAndIsChecked) {
    // GIVEN [plan] no_window_timeout_s = 45 THEN both readers accept it
    const auto root = parse_toml_string("[plan]\nno_window_timeout_s = 45\n");
    EXPECT_EQ(load_sequencer_config(root).no_window_timeout_us, 45 * kS);
    EXPECT_NO_THROW(load_plan_config(root, {0, 0, 10, 0, 10, 10}, PlanConfig().objective));
    // GIVEN no key THEN the default is 60 s
    EXPECT_EQ(load_sequencer_config(parse_toml_string("")).no_window_timeout_us, 60 * kS);
    // GIVEN 0 s THEN ConfigError naming the key
    try {
        load_sequencer_config(parse_toml_string("[plan]\nno_window_timeout_s = 0\n"));
        FAIL() << "no_window_timeout_s = 0 accepted";
    } catch (const ConfigError &e) {
        EXPECT_NE(std::string(e.what()).find("no_window_timeout_s"), std::string::npos);
    }
    // GIVEN a non-positive timeout built in code THEN the core refuses to start
    SequencerConfig c;
    c.no_window_timeout_us = 0;
    EXPECT_THROW(MissionSequencer(c, PlanConfig()), ConfigError);
}

} // namespace
} // namespace cov
