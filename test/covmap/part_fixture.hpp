// part_fixture.hpp - grids, look models and legs of the seeded survey for the
// tests of MapCore's parts (leg tracker, window folder, publisher).
#ifndef COV_TEST_COVMAP_PART_FIXTURE_HPP
#define COV_TEST_COVMAP_PART_FIXTURE_HPP

#include "map_fixture.hpp"
#include "map_leg.hpp"

namespace covtest {

inline cov_pose_sample_t pose_of(const Pose &p) {
    cov_pose_sample_t s{};
    s.utime = p.utime;
    s.x_m = p.x;
    s.y_m = p.y;
    s.heading_rad = p.heading;
    s.cov_xx_m2 = s.cov_yy_m2 = p.var;
    return s;
}

inline std::vector<cov_pose_sample_t> poses_of(const std::vector<Pose> &v) {
    std::vector<cov_pose_sample_t> out;
    for (const Pose &p : v)
        out.push_back(pose_of(p));
    return out;
}

/// The presets at default levels, and grids of small_config()'s geometry.
struct Parts {
    cov::LookModels models{cov_levels_t{}};
    cov_grid_config_t gc{};
    Parts() {
        for (const char *const *n = cov_curve_preset_names(); *n; ++n) {
            cov_curve_t *c = nullptr;
            EXPECT_EQ(cov_curve_preset(*n, &c), COV_OK);
            models.add(*n, cov::CurvePtr(c));
        }
        cov_levels_t lv{};
        EXPECT_EQ(cov_levels_default(COV_K_DEFAULT, nullptr, 0, &lv), COV_OK);
        models.set_levels(lv);
        gc.origin_x_m = 0;
        gc.origin_y_m = 0;
        gc.cell_m = 0.5;
        gc.width_cells = 400;
        gc.height_cells = 300;
        gc.levels = lv;
    }
    cov::GridPtr grid() const {
        cov_grid_t *g = nullptr;
        EXPECT_EQ(cov_grid_create(&gc, &g), COV_OK);
        return cov::GridPtr(g);
    }
};

/// One closed leg along the filtered poses of survey leg k (window k).
inline cov::Leg filtered_leg(const Survey &sv, size_t k) {
    cov::Leg leg;
    leg.window_id = static_cast<int64_t>(k);
    leg.curve = "cobble-10m";
    leg.samples = poses_of(sv.filtered[k]);
    leg.axis_heading_rad = leg.samples.front().heading_rad;
    EXPECT_EQ(cov_pass_axis_from_heading(leg.samples[0].x_m, leg.samples[0].y_m,
                                         leg.axis_heading_rad, &leg.axis),
              COV_OK);
    double first = 0;
    EXPECT_EQ(
        cov_pass_span_m(leg.samples.data(), leg.samples.size(), &leg.axis, &first, &leg.a_done_m),
        COV_OK);
    leg.open = false;
    return leg;
}

} // namespace covtest

#endif
