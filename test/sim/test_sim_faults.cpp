// Injected faults ([sim] fault_*): a receiver that jumps for one whole surfacing,
// and a compass whose error steps.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cov/common/geo.hpp"
#include "cov/common/toml_table.hpp"
#include "covsim/sim_config.hpp"
#include "covsim/sim_core.hpp"
#include "sim_recorder.hpp"

namespace cov::test {
namespace {

/** The recorder, plus the surfacing (tracks completed) of every fix. */
struct FaultRec : Rec {
    std::vector<int64_t> fix_surfacing;
    std::vector<TruthSample> fix_truth;
    void on_gps(const GpsSample &g, bool o) override {
        Rec::on_gps(g, o);
        fix_surfacing.push_back(s->counters().tracks_completed);
        fix_truth.push_back(s->truth());
    }
};

FaultRec fly_default(const sim::SimParams &p) {
    sim::Sim s(p);
    FaultRec rec;
    fly(&s, shuttle(4, 120.0), &rec);
    return rec;
}

TEST(SimFaults, GpsJumpMovesEveryFixOfOneSurfacingAndNothingElse) {
    // GIVEN the default profile without random outliers, every fix of the
    // second surfacing 300 m east
    sim::SimParams p = profile("default", 7);
    p.gps_outlier_prob = 0.0;
    p.fault_gps_offset_m = 300.0;
    p.fault_gps_surfacing = 2;
    // WHEN it flies four tracks
    const FaultRec r = fly_default(p);
    // THEN the fixes of the second surfacing are 300 m east of the true position
    // and flagged as not the vehicle's; every other surfaced fix is within 5
    // sigma (2 m) of it
    const LocalFrame frame(p.origin);
    int moved = 0, good = 0;
    for (size_t i = 0; i < r.gps.size(); ++i) {
        if (r.gps[i].depth_m > 0.0)
            continue; // a stale fix after the dive (none in this profile)
        double x = 0, y = 0;
        ASSERT_TRUE(frame.to_local(r.gps[i].g.lat_deg, r.gps[i].g.lon_deg, &x, &y));
        const bool in_fault = r.fix_surfacing[i] == 2;
        EXPECT_NEAR(x - r.fix_truth[i].x_m, in_fault ? 300.0 : 0.0, 10.0) << "fix " << i;
        EXPECT_NEAR(y - r.fix_truth[i].y_m, 0.0, 10.0) << "fix " << i;
        EXPECT_EQ(r.gps[i].outlier, in_fault) << "fix " << i;
        moved += in_fault;
        good += !in_fault;
    }
    EXPECT_GE(moved, 20); // the whole surfacing, at 1 Hz
    EXPECT_GE(good, 40);
}

TEST(SimFaults, CompassStepChangesTheErrorByItsSizeFromItsTimeOnAndTruthSaysSo) {
    // GIVEN a 30 deg compass step 400 s after the start
    sim::SimParams clean = profile("default", 9);
    sim::SimParams faulty = clean;
    faulty.fault_compass_step_rad = deg2rad(30.0);
    faulty.fault_compass_step_at_s = 400.0;
    // WHEN both fly the same tracks
    const FaultRec a = fly_default(clean), b = fly_default(faulty);
    // THEN every heading from 400 s on reads 30 deg more (while the vehicle, whose
    // helm steers by that compass, is still on the same heading before the step),
    // and TRUTH's compass error says the same
    ASSERT_GT(b.heading.size(), 10u);
    const int64_t at_us = clean.start_utime + 400 * 1000000LL;
    int before = 0, after = 0;
    for (size_t i = 0; i < b.heading.size(); ++i) {
        const double err = wrap_pi(b.heading[i].h.heading_rad - b.heading[i].t.heading_rad);
        const double truth_err = b.heading[i].t.compass_bias_rad;
        if (b.heading_true_us[i] < at_us) {
            ASSERT_EQ(b.heading[i].h.heading_rad, a.heading[i].h.heading_rad) << i;
            ++before;
        } else {
            EXPECT_NEAR(rad2deg(wrap_pi(truth_err - a.heading[i].t.compass_bias_rad)), 30.0, 1e-9);
            ++after;
        }
        EXPECT_NEAR(rad2deg(wrap_pi(err - truth_err)), 0.0, 5 * 0.5) << i; // the 0.5 deg noise
    }
    EXPECT_GT(before, 100);
    EXPECT_GT(after, 100);
}

TEST(SimFaults, ConfigKeysLoadAndBadValuesAreRefusedByName) {
    // GIVEN the fault keys in [sim]
    const sim::SimParams p = sim::load_sim_config(
        parse_toml_string("[sim]\nfault_gps_offset_m = 300\nfault_gps_surfacing = 3\n"
                          "fault_compass_step_deg = 30\nfault_compass_step_at_s = 1500\n"));
    // THEN they are read in their units
    EXPECT_DOUBLE_EQ(p.fault_gps_offset_m, 300.0);
    EXPECT_EQ(p.fault_gps_surfacing, 3);
    EXPECT_NEAR(p.fault_compass_step_rad, deg2rad(30.0), 1e-15);
    EXPECT_DOUBLE_EQ(p.fault_compass_step_at_s, 1500.0);
    // AND the shipped config has them off; a surfacing below 1 is refused by name
    const sim::SimParams d = sim::load_sim_config(parse_toml_file(COV_TEST_CONFIG));
    EXPECT_EQ(d.fault_gps_offset_m, 0.0);
    EXPECT_EQ(d.fault_compass_step_rad, 0.0);
    try {
        sim::load_sim_config(parse_toml_string("[sim]\nfault_gps_surfacing = 0\n"));
        ADD_FAILURE() << "fault_gps_surfacing = 0 accepted";
    } catch (const ConfigError &e) {
        EXPECT_NE(std::string(e.what()).find("fault_gps_surfacing"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace cov::test
