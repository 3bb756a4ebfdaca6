// covmap leg tracker: legs from SONAR, VEHICLE and NAV by utime.
#include <gtest/gtest.h>

#include "leg_tracker.hpp"
#include "part_fixture.hpp"

using namespace covtest;

namespace {

constexpr int64_t kT0 = 1700000000000000;
constexpr int64_t kDt = 200000; // 5 Hz NAV

cov_pose_sample_t nav_at(int i, double heading_rad = 0.0) {
    return pose_of(Pose{kT0 + i * kDt, 100.0, 20.0 + 0.3 * i, heading_rad, 1.0});
}

// NAV i = 0..99 north at 5 Hz in window 0; the sonar on at NAV 5; the vehicle
// on track from just after NAV 20 to just after NAV 70. vehicle_first: both
// VEHICLE changes arrive before any NAV (ahead of the poses they fall between).
cov::LegTracker run(bool vehicle_first) {
    cov::LegTracker t(20.0, 3.0, "cobble-10m");
    t.on_sonar(kT0 + 5 * kDt, true, "sand-20m");
    auto vehicle = [&t](int after_nav, int8_t mode) {
        t.on_vehicle(kT0 + after_nav * kDt + 1, mode);
    };
    if (vehicle_first) {
        vehicle(70, cov::vehicle_t::MODE_SURFACED);
        vehicle(20, cov::vehicle_t::MODE_ON_TRACK);
    }
    for (int i = 0; i < 100; i++) {
        if (!vehicle_first && i == 21)
            vehicle(20, cov::vehicle_t::MODE_ON_TRACK);
        if (!vehicle_first && i == 71)
            vehicle(70, cov::vehicle_t::MODE_SURFACED);
        t.on_nav(nav_at(i), 0, -1);
    }
    return t;
}

} // namespace

TEST(LegTracker, ALegSpansTheNavsOnTrackWhateverOrderTheVehicleArrivesIn) {
    // GIVEN a straight run with the sonar on, on track from NAV 21 to NAV 70
    for (bool vehicle_first : {false, true}) {
        // WHEN the VEHICLE changes arrive in time order, or both ahead of the NAVs
        cov::LegTracker t = run(vehicle_first);
        // THEN there is one leg, from the first NAV on track to the last one,
        // of the sonar's curve and the NAV's window
        ASSERT_EQ(t.legs().size(), 1u) << vehicle_first;
        const cov::Leg &leg = t.legs().front();
        EXPECT_EQ(leg.samples.front().utime, kT0 + 21 * kDt) << vehicle_first;
        EXPECT_EQ(leg.samples.back().utime, kT0 + 70 * kDt) << vehicle_first;
        EXPECT_EQ(leg.samples.size(), 50u);
        EXPECT_EQ(leg.curve, "sand-20m");
        EXPECT_EQ(leg.window_id, 0);
        EXPECT_FALSE(leg.open); // closed by the NAV after the vehicle surfaced
    }
}

TEST(LegTracker, ATurnEndsTheLegAndAFastTurnStartsNone) {
    // GIVEN a tracker on track with the sonar on
    cov::LegTracker t(20.0, 3.0, "cobble-10m");
    t.on_sonar(kT0, true, "cobble-10m");
    t.on_vehicle(kT0, cov::vehicle_t::MODE_ON_TRACK);
    for (int i = 1; i <= 30; i++)
        EXPECT_EQ(t.on_nav(nav_at(i), 0, -1) != nullptr, i > 1) << i; // the first starts it
    // WHEN the heading swings 30 deg in one NAV (150 deg/s), then holds
    for (int i = 31; i <= 40; i++)
        EXPECT_EQ(t.on_nav(nav_at(i, 0.5236), 0, -1) != nullptr, i >= 33) << i;
    // THEN the first leg ended at NAV 30 and the turn started no leg (its
    // rate was above 3 deg/s) until the heading held: NAV 32 starts the next
    ASSERT_EQ(t.legs().size(), 2u);
    EXPECT_EQ(t.legs()[0].samples.back().utime, kT0 + 30 * kDt);
    EXPECT_FALSE(t.legs()[0].open);
    EXPECT_EQ(t.legs()[1].samples.front().utime, kT0 + 32 * kDt);
    EXPECT_TRUE(t.legs()[1].open);
}

TEST(LegTracker, TakeThroughHandsOverTheFoldedWindowsLegsOnly) {
    // GIVEN legs in windows 0 and 1, the one of window 1 still open
    cov::LegTracker t(20.0, 3.0, "cobble-10m");
    t.on_sonar(kT0, true, "cobble-10m");
    t.on_vehicle(kT0, cov::vehicle_t::MODE_ON_TRACK);
    for (int i = 1; i <= 40; i++)
        t.on_nav(nav_at(i), i <= 20 ? 0 : 1, -1);
    ASSERT_EQ(t.legs().size(), 2u);
    // WHEN window 0 is folded THEN its leg leaves, window 1's stays open
    std::vector<cov::Leg> w0 = t.take_through(0);
    ASSERT_EQ(w0.size(), 1u);
    EXPECT_EQ(w0[0].window_id, 0);
    ASSERT_EQ(t.legs().size(), 1u);
    EXPECT_TRUE(t.legs()[0].open);
    // WHEN window 1 is folded THEN its open leg is closed and handed over
    std::vector<cov::Leg> w1 = t.take_through(1);
    ASSERT_EQ(w1.size(), 1u);
    EXPECT_FALSE(w1[0].open);
    EXPECT_EQ(w1[0].samples.size(), 20u);
    EXPECT_TRUE(t.legs().empty());
    // AND a NAV of a folded window starts no leg
    EXPECT_EQ(t.on_nav(nav_at(41), 1, 1), nullptr);
    EXPECT_TRUE(t.legs().empty());
}
