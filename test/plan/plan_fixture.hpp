// plan_fixture.hpp - the covplan tests' constructed maps: a 120 m x 80 m
// workspace on a 0.5 m grid, and passes flown exactly along a line.
#ifndef COV_TEST_PLAN_FIXTURE_HPP
#define COV_TEST_PLAN_FIXTURE_HPP

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "leg_geometry.hpp"
#include "libcov/handles.hpp"
#include "plan_core.hpp"

namespace plan_test {

struct Maps {
    cov_grid_t *g = nullptr;
    cov_lookmodel_t *lm = nullptr;
    cov_curve_t *c = nullptr;
    ~Maps() {
        cov_grid_destroy(g);
        cov_lookmodel_destroy(lm);
        cov_curve_destroy(c);
    }
};

inline cov::PlanConfig config() {
    cov::PlanConfig p;
    p.workspace_xy_m = {0, 0, 120, 0, 120, 80, 0, 80};
    p.run_in_m = 10;
    p.eval_row_step = 1;
    return p;
}

// a grid covering the workspace + 40 m, levels as covmap would make them
inline void make_maps(Maps *m, const cov::PlanConfig &p) {
    ASSERT_EQ(cov_curve_preset(p.curve.c_str(), &m->c), COV_OK);
    const double must[] = {p.objective.w_thresh, p.objective.w_avg, cov_curve_peak(m->c)};
    cov_grid_config_t gc{};
    gc.origin_x_m = -40;
    gc.origin_y_m = -40;
    gc.cell_m = 0.5;
    gc.width_cells = 400;
    gc.height_cells = 320;
    ASSERT_EQ(cov_levels_default(16, must, 3, &gc.levels), COV_OK);
    ASSERT_EQ(cov_grid_create(&gc, &m->g), COV_OK);
    ASSERT_EQ(cov_lookmodel_create(m->c, &gc.levels, &m->lm), COV_OK);
}

// fly a N-S pass exactly along x (with the given std profile)
inline void fly(Maps *m, double x, bool north, double y0, double y1, double sigma) {
    std::vector<cov_pose_sample_t> s;
    for (int i = 0; i <= 100; i++) {
        const double f = i / 100.0;
        cov_pose_sample_t p{};
        p.utime = i * 1000000;
        p.x_m = x;
        p.y_m = north ? y0 + f * (y1 - y0) : y1 - f * (y1 - y0);
        p.heading_rad = north ? 0.0 : M_PI;
        p.cov_xx_m2 = p.cov_yy_m2 = sigma * sigma;
        s.push_back(p);
    }
    ASSERT_EQ(cov_pass_apply(m->g, m->lm, s.data(), s.size(), nullptr), COV_OK);
}

// The workspace polygon of config() and its legs, for a PassScorer.
struct Box {
    cov::WorkspacePtr ws;
    cov::LegGeometry legs;
    explicit Box(const cov::PlanConfig &p) : legs(0, 0, 120, 80, p.run_in_m) {
        cov_workspace_t *w = nullptr;
        EXPECT_EQ(cov_workspace_create(p.workspace_xy_m.data(), 4, &w), COV_OK);
        ws.reset(w);
    }
};

} // namespace plan_test

#endif // COV_TEST_PLAN_FIXTURE_HPP
