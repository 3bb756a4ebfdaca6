// The planner's shared pieces on their own: the leg geometry (candidate
// generation) and the drift model (what the scorer predicts a pass with).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drift_model.hpp"
#include "leg_geometry.hpp"

namespace {

const cov::LegGeometry kLegs(0, 0, 120, 80, 10); // 120 m x 80 m box, 10 m run-in

cov_grid_config_t half_metre_grid() {
    cov_grid_config_t g{};
    g.origin_x_m = -40;
    g.origin_y_m = -40;
    g.cell_m = 0.5;
    g.width_cells = 400;
    g.height_cells = 320;
    return g;
}

} // namespace

TEST(LegGeometry, ALegStartsAtTheNearerEndAndRunsInBeyondTheBox) {
    // GIVEN a vehicle south of the box, then one north of it
    // WHEN the leg at 30 m is laid out for each
    const cov::PlannedLeg up = kLegs.leg_at(30, -5), down = kLegs.leg_at(30, 85);
    // THEN it runs from the nearer end, 10 m beyond the box at both ends
    EXPECT_TRUE(up.north);
    EXPECT_EQ(up.start_y_m, -10);
    EXPECT_EQ(up.end_y_m, 90);
    EXPECT_FALSE(down.north);
    EXPECT_EQ(down.start_y_m, 90);
    EXPECT_EQ(down.end_y_m, -10);
    EXPECT_EQ(up.start_x_m, 30);
    EXPECT_EQ(down.end_x_m, 30);
    EXPECT_EQ(kLegs.length_m(), 100);
    // AND a vehicle exactly half-way heads north
    EXPECT_TRUE(kLegs.heads_north_from(40));
}

TEST(LegGeometry, CandidateOffsetsAreCellCentresFromLoToHi) {
    // GIVEN a 0.5 m grid WHEN offsets 0.1 .. 4.1 step 1 are generated
    const std::vector<double> off = cov::LegGeometry::offsets(half_metre_grid(), 0.1, 4.1, 1.0);
    // THEN there are five, each the centre of the column holding lo + i * step
    ASSERT_EQ(off.size(), 5u);
    for (size_t i = 0; i < off.size(); i++) {
        const double x = 0.1 + static_cast<double>(i);
        EXPECT_NEAR(off[i], std::floor(x / 0.5) * 0.5 + 0.25, 1e-12) << i;
    }
}

TEST(DriftModel, RepeatsTheObservedOffsetPerDirectionWithItsVariability) {
    // GIVEN no observations: the dead-reckoning model, no offset
    cov::DriftModel m(kLegs, 2.0, 0.005, 10.0);
    EXPECT_EQ(m.offset_m(true, 3), 0.0);
    const double s_mid = 3.5 * kLegs.length_m() / cov::DriftModel::kBands;
    EXPECT_DOUBLE_EQ(m.sigma_m(true, 3), std::sqrt(4.0 + std::pow(0.005 * s_mid, 2)));
    // WHEN two northbound tracks drifted 4 m and 6 m east along their whole length
    auto track = [](double x) {
        std::vector<cov_pose_sample_t> s;
        for (int i = 0; i < 100; i++) {
            cov_pose_sample_t p{};
            p.x_m = x;
            p.y_m = -10 + i; // -10 .. 89: every band
            s.push_back(p);
        }
        return s;
    };
    m.observe(track(34), 30, true);
    EXPECT_DOUBLE_EQ(m.offset_m(true, 5), 4.0); // one observation: its offset
    m.observe(track(36), 30, true);
    // THEN northbound passes are predicted at the mean offset, with the
    // deviation of the second from the first prediction as variability
    for (int b = 0; b < cov::DriftModel::kBands; b++) {
        EXPECT_DOUBLE_EQ(m.offset_m(true, b), 5.0) << b;
        EXPECT_DOUBLE_EQ(m.sigma_m(true, b), std::sqrt(4.0 + 4.0)) << b;
    }
    // AND southbound passes are untouched
    EXPECT_EQ(m.offset_m(false, 5), 0.0);
}
