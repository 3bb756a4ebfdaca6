// transit_cost.hpp - the path from where the vehicle is to the start of a leg.
//
// The shortest Dubins path (dubins.hpp) at turn_radius_m from the vehicle's
// pose to the leg's start on the leg's heading: the one place the planner asks
// for a transit length (the per-metre objective, planner_adaptive.hpp).
#ifndef COV_COVPLAN_TRANSIT_COST_HPP
#define COV_COVPLAN_TRANSIT_COST_HPP

namespace cov {

/// A vehicle pose on the plane (local frame, m; heading clockwise from north,
/// rad, as covsim's helm steers: atan2(dx, dy)).
struct TransitPose {
    double x_m = 0, y_m = 0;
    double heading_rad = 0; ///< NaN: unknown (no turn counted at the start)
};

/// Path length (m) from `from` to `to` ending on to.heading_rad, turning at
/// turn_radius_m (0: the straight line). Cannot fail; never negative.
double transit_cost_m(const TransitPose &from, const TransitPose &to, double turn_radius_m);

} // namespace cov

#endif // COV_COVPLAN_TRANSIT_COST_HPP
