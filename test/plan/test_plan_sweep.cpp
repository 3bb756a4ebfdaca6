// test_plan_sweep.cpp - the adaptive sweep starts from the workspace edge
// nearer the vehicle (issue 15: fewer metres).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "plan_fixture.hpp"

namespace {

using plan_test::config;
using plan_test::fly;
using plan_test::make_maps;
using plan_test::Maps;

/// Fly the adaptive planner's decisions exactly from a vehicle at (vx, vy);
/// the offsets of the tracks it chose, and whether it ended with the
/// objective met.
struct Flown {
    std::vector<double> offsets;
    std::vector<std::string> reasons;
    bool met = false;
};

Flown fly_mission(const cov::PlanConfig &p, Maps *m, double vx, double vy) {
    auto plan = cov::PlanCore::create(p);
    Flown out;
    for (int k = 0; k < 20; k++) {
        const cov::PlanDecision d = plan->decide(m->g, vx, vy);
        if (d.done) {
            out.met = d.objective_met;
            break;
        }
        const bool north = d.end_y_m > d.start_y_m;
        EXPECT_TRUE(d.reason.rfind("sweep:", 0) != 0 || d.predicted_area_mean >= p.objective.w_avg)
            << d.reason;
        fly(m, d.offset_m, north, std::min(d.start_y_m, d.end_y_m),
            std::max(d.start_y_m, d.end_y_m), p.sigma0_m);
        out.offsets.push_back(d.offset_m);
        out.reasons.push_back(d.reason);
        vx = d.end_x_m;
        vy = d.end_y_m;
    }
    return out;
}

TEST(PlanSweep, TheSweepStartsFromTheEdgeNearerTheVehicle) {
    // GIVEN the 120 m x 80 m box, an empty map and a vehicle at its east edge
    cov::PlanConfig p = config();
    Maps east, west;
    make_maps(&east, p);
    make_maps(&west, p);
    // WHEN the adaptive planner's tracks are flown exactly from there
    const Flown e = fly_mission(p, &east, 120.0, -p.run_in_m);
    // THEN the first track lies within the sonar's reach of the east edge, the
    // sweep's tracks advance westward (each sweep track west of the one before)
    // and the objective is met
    ASSERT_GE(e.offsets.size(), 3u);
    EXPECT_GT(e.offsets[0], 90.0);
    double last_sweep = INFINITY;
    for (size_t i = 0; i < e.offsets.size(); i++)
        if (e.reasons[i].rfind("sweep", 0) == 0) {
            EXPECT_LT(e.offsets[i], last_sweep) << e.reasons[i];
            last_sweep = e.offsets[i];
        }
    EXPECT_TRUE(e.met);
    // AND from the west edge it is the mirror image: the first track near the
    // west edge, as before the start edge was chosen
    const Flown w = fly_mission(p, &west, 0.0, -p.run_in_m);
    ASSERT_GE(w.offsets.size(), 3u);
    EXPECT_LT(w.offsets[0], 30.0);
    EXPECT_TRUE(w.met);
    // the same number of tracks either way, within one (the grid's cells are
    // not symmetric about the box's centre line)
    EXPECT_NEAR(static_cast<double>(e.offsets.size()), static_cast<double>(w.offsets.size()), 1.0);
}

} // namespace
