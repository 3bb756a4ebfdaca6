// path_report.cpp - see path_report.hpp.
#include "path_report.hpp"

#include <string>

#include "cov/common/core_status.hpp"
#include "libcov/handles.hpp"
#include "planner_lawnmower.hpp"

namespace cov {

double vehicle_turn_radius_m(const sim::SimParams &sim) {
    if (!(sim.speed_mps > 0) || !(sim.max_turn_rate_rad_s > 0))
        return 0;
    return sim.speed_mps / sim.max_turn_rate_rad_s;
}

double ideal_lawnmower_path_m(const PlanConfig &plan, double spacing_m, double launch_x_m,
                              double launch_y_m, double radius_m) {
    if (!(radius_m > 0))
        throw ConfigError("turn radius " + std::to_string(radius_m) +
                          " m: must be > 0 ([sim] speed_mps / max_turn_rate_rad_s)");
    const std::vector<double> &xy = plan.workspace_xy_m;
    cov_workspace_t *w = nullptr;
    const bool made = xy.size() >= 6 && xy.size() % 2 == 0 &&
                      cov_workspace_create(xy.data(), xy.size() / 2, &w) == COV_OK;
    const WorkspacePtr ws(w); // owned before anything can throw
    if (!made || !(spacing_m > 0))
        throw ConfigError("[plan] workspace of " + std::to_string(xy.size()) +
                          " coordinates and spacing " + std::to_string(spacing_m) +
                          " m: not a valid polygon, or a spacing not > 0");
    // the planner's legs: at the survey heading across the workspace's extent
    // in that frame (the bounding box at heading 0), not clipped
    const LegGeometry legs = LegGeometry::of_workspace(
        ws.get(), survey_axis_rad(plan.survey_heading_rad), plan.run_in_m);
    const std::vector<double> offsets = lawnmower_offsets(legs.xmin_m(), legs.xmax_m(), spacing_m);
    double launch_c = 0, launch_s = 0, path_m = 0;
    legs.from_local(launch_x_m, launch_y_m, &launch_c, &launch_s);
    (void)cheapest_lawnmower_order(legs, offsets, launch_c, launch_s, radius_m, &path_m);
    return path_m;
}

} // namespace cov
