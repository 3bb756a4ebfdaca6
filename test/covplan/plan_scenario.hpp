// plan_scenario.hpp - a constructed closed loop for the planner strategies:
// a 120 m x 80 m workspace on a 0.5 m grid, each decided track flown along its
// line plus a fixed cross-track drift (east when heading north, west when
// heading south: a compass bias), its smoothed trajectory fed back. Uses only
// PlanCore's public API, so the same scenario runs against any PlanCore.
#ifndef COV_TEST_COVPLAN_PLAN_SCENARIO_HPP
#define COV_TEST_COVPLAN_PLAN_SCENARIO_HPP

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "libcov/cov.h"
#include "plan_core.hpp"

namespace plan_test {

/// What one decision chose.
struct Step {
    bool done = false;
    double offset_m = 0, benefit_bits = 0, area_mean = 0, start_y_m = 0;
    int candidates = 0;
    std::string reason;
};

inline cov::PlanConfig scenario_config(cov::PlannerKind kind,
                                       cov::StopRule rule = cov::StopRule::kExpectation) {
    cov::PlanConfig p;
    p.planner = kind;
    p.stop_rule = rule;
    p.confidence = 0.99;
    p.workspace_xy_m = {0, 0, 120, 0, 120, 80, 0, 80};
    p.run_in_m = 10;
    p.eval_row_step = 2;
    p.select = cov::SelectRule::kMaxBenefit; // the recorded decisions are of the paper's max-B rule
    return p;
}

/// A grid over the workspace + 40 m, levels as covmap makes them; the caller
/// owns the grid and the look model. The model is untabled (looks by
/// cov_look_miss_q16, as when the decisions below were recorded): these tests
/// are about the planner's choices, not the pass kernel's look tables.
inline bool scenario_map(const cov::PlanConfig &p, const cov_curve_t *curve, cov_grid_t **g,
                         cov_lookmodel_t **lm) {
    const double must[] = {p.objective.w_thresh, p.objective.w_avg, cov_curve_peak(curve)};
    const double margin_m = 40;
    cov_grid_config_t gc{};
    gc.cell_m = 0.5;
    gc.origin_x_m = gc.origin_y_m = -margin_m;
    gc.width_cells = static_cast<int32_t>((120 + 2 * margin_m) / gc.cell_m);
    gc.height_cells = static_cast<int32_t>((80 + 2 * margin_m) / gc.cell_m);
    return cov_levels_default(16, must, 3, &gc.levels) == COV_OK &&
           cov_grid_create(&gc, g) == COV_OK &&
           cov_lookmodel_create_untabled(curve, &gc.levels, lm) == COV_OK;
}

/// The pass actually flown for a decision: its line + drift_m to starboard.
inline std::vector<cov_pose_sample_t> flown(const cov::PlanDecision &d, double drift_m) {
    std::vector<cov_pose_sample_t> s;
    const bool north = d.end_y_m > d.start_y_m;
    for (int i = 0; i <= 100; i++) {
        cov_pose_sample_t p{};
        p.utime = i * 1000000;
        p.x_m = d.offset_m + (north ? drift_m : -drift_m);
        p.y_m = d.start_y_m + i / 100.0 * (d.end_y_m - d.start_y_m);
        p.heading_rad = north ? 0.0 : M_PI;
        p.cov_xx_m2 = p.cov_yy_m2 = 1.5 * 1.5;
        s.push_back(p);
    }
    return s;
}

/// Decide, fly, observe, up to max_steps decisions (or done); empty on a setup error.
inline std::vector<Step> run_scenario(cov::PlannerKind kind, double drift_m, int max_steps,
                                      cov::StopRule rule = cov::StopRule::kExpectation) {
    const cov::PlanConfig p = scenario_config(kind, rule);
    cov_curve_t *curve = nullptr;
    cov_grid_t *g = nullptr;
    cov_lookmodel_t *lm = nullptr;
    std::vector<Step> out;
    auto plan = cov::PlanCore::create(p);
    if (plan && cov_curve_preset(p.curve.c_str(), &curve) == COV_OK &&
        scenario_map(p, curve, &g, &lm)) {
        double vy = -p.run_in_m;
        for (int k = 0; k < max_steps; k++) {
            const cov::PlanDecision d = plan->decide(g, 0, vy);
            out.push_back({d.done, d.offset_m, d.benefit_bits, d.predicted_area_mean, d.start_y_m,
                           d.candidates, d.reason});
            if (d.done)
                break;
            const std::vector<cov_pose_sample_t> s = flown(d, drift_m);
            cov_pass_apply(g, lm, s.data(), s.size(), nullptr);
            plan->observe_trajectory(s);
            vy = d.end_y_m;
        }
    }
    cov_lookmodel_destroy(lm);
    cov_grid_destroy(g);
    cov_curve_destroy(curve);
    return out;
}

} // namespace plan_test

#endif // COV_TEST_COVPLAN_PLAN_SCENARIO_HPP
