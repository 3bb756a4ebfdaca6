// path_report.hpp - the path report of a mission (summary.json "survey_m",
// "transit_m", "ideal_lawnmower_m", "efficiency"; docs/planning-dubins.md):
// what the vehicle's true path is compared with.
//
// The reference is geometric, the same for every seed of a configuration: the
// lawnmower at the ideal spacing (ideal_lawnmower_spacing_m(), 22.1 m for
// cobble) over the planner's legs (the workspace's bounding box, run_in_m
// beyond it), flown in its cheapest order (planner_lawnmower.hpp: sequential
// or interlaced, whichever is shorter) from the simulator's launch point,
// with Dubins turns at the vehicle's radius. Dubins turns are the shortest a
// vehicle can fly, so the reference is a lower bound on what that lawnmower
// would fly, and efficiency = path / reference errs on the high side.
#ifndef COV_COVMISSION_PATH_REPORT_HPP
#define COV_COVMISSION_PATH_REPORT_HPP

#include "covsim/sim_core.hpp"
#include "plan_types.hpp"

namespace cov {

/// The vehicle's minimum turn radius (m): its survey speed over its turn-rate
/// limit. 0 if either is not > 0.
double vehicle_turn_radius_m(const sim::SimParams &sim);

/// The reference path (m) above, for the planner config `plan` (its
/// workspace and run_in_m) at the ideal spacing_m (PlanCore::
/// lawnmower_spacing_m()), launched at (launch_x_m, launch_y_m) with turns at
/// radius_m. Throws cov::ConfigError for a workspace the planner would refuse,
/// spacing_m <= 0 or radius_m <= 0.
double ideal_lawnmower_path_m(const PlanConfig &plan, double spacing_m, double launch_x_m,
                              double launch_y_m, double radius_m);

} // namespace cov

#endif // COV_COVMISSION_PATH_REPORT_HPP
