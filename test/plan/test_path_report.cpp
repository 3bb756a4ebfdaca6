// test_path_report.cpp - the reference of covmission's path report
// (tools/covmission/path_report.hpp): the ideal-spacing lawnmower's Dubins path.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cov/common/core_status.hpp"
#include "path_report.hpp"
#include "plan_core.hpp"
#include "planner_lawnmower.hpp"

namespace {

constexpr double kRunIn = 20, kHeight = 200;

// A planner config over a box `width_m` wide (the default's 200 m high).
cov::PlanConfig box(double width_m) {
    cov::PlanConfig p;
    p.workspace_xy_m = {0, 0, width_m, 0, width_m, kHeight, 0, kHeight};
    p.run_in_m = kRunIn;
    return p;
}

double ideal_spacing_m() {
    return cov::PlanCore(box(100)).lawnmower_spacing_m();
}

} // namespace

// GIVEN 4 legs at the ideal spacing s, a vehicle turning at r = s / 2 and
//       launched at the first leg's southern end
// WHEN  the reference path is computed
// THEN  it is the 4 legs and 3 half circles (sequential, the cheapest when
//       s >= 2r): 4 (200 + 2 x 20) + 3 pi r
TEST(PathReport, LawnmowerAtTwoRadiiIsLegsAndHalfCircles) {
    const double s = ideal_spacing_m();
    ASSERT_GT(s, 10);
    const double r = s / 2;
    const double got = cov::ideal_lawnmower_path_m(box(3 * s), s, 0, -kRunIn, r);
    EXPECT_NEAR(got, 4 * (kHeight + 2 * kRunIn) + 3 * M_PI * r, 1e-6);
}

// GIVEN the same lawnmower launched 1 km west of its first leg's start
// THEN  the reference grows by the 1 km plus at most a turn onto the leg
TEST(PathReport, TheTransitFromTheLaunchPointCounts) {
    const double s = ideal_spacing_m(), r = s / 2;
    const double near = cov::ideal_lawnmower_path_m(box(3 * s), s, 0, -kRunIn, r);
    const double far = cov::ideal_lawnmower_path_m(box(3 * s), s, -1000, -kRunIn, r);
    EXPECT_GE(far, near + 1000 - 1e-9);
    EXPECT_LE(far, near + 1000 + 2 * M_PI * r);
}

// GIVEN the default box, launch (0, 0) and the default vehicle (1.5 m/s, 6 deg/s)
// THEN  its radius is 14.3 m, and the reference is the interlaced order's
//       path, below the sequential lawnmower's: 15 legs of 240 m plus turns
TEST(PathReport, DefaultScenarioReference) {
    const cov::sim::SimParams sim;
    const double r = cov::vehicle_turn_radius_m(sim);
    EXPECT_NEAR(r, 1.5 / (6 * M_PI / 180), 1e-9);
    const double s = ideal_spacing_m();
    const double got = cov::ideal_lawnmower_path_m(box(300), s, 0, 0, r);
    const cov::LegGeometry legs(0, 0, 300, kHeight, kRunIn);
    const std::vector<double> off = cov::lawnmower_offsets(0, 300, s);
    const double seq = cov::lawnmower_path_m(legs, off, cov::lawnmower_orders(15, 1)[0], 0, 0, r);
    ASSERT_EQ(off.size(), 15u);
    EXPECT_LT(got, seq);
    EXPECT_GT(got, 15 * (kHeight + 2 * kRunIn));
}

// GIVEN a vehicle with no speed or turn rate, or a spacing of 0
// THEN  the radius is 0 and the reference refuses it naming the value
TEST(PathReport, RefusesNoRadiusOrSpacing) {
    cov::sim::SimParams sim;
    sim.max_turn_rate_rad_s = 0;
    EXPECT_EQ(cov::vehicle_turn_radius_m(sim), 0);
    EXPECT_THROW(cov::ideal_lawnmower_path_m(box(300), 22.1, 0, 0, 0), cov::ConfigError);
    EXPECT_THROW(cov::ideal_lawnmower_path_m(box(300), 0, 0, 0, 14.3), cov::ConfigError);
}
