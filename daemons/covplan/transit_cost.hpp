// transit_cost.hpp - the path from where the vehicle is to the start of a leg.
//
// A stand-in for the shortest Dubins path (dubins.hpp, issue 15 item 3): the
// vehicle turns at turn_radius_m from its heading onto the bearing to the
// leg's start, runs straight, and turns onto the leg's heading. Cost =
// straight-line distance + turn_radius_m * (|turn 1| + |turn 2|); with the
// two points closer than a turn diameter it is shorter than the Dubins path.
// The one place the planner asks for a transit length: swapping in Dubins is
// the body of transit_cost_m().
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
/// turn_radius_m (>= 0). Cannot fail; never negative.
double transit_cost_m(const TransitPose &from, const TransitPose &to, double turn_radius_m);

} // namespace cov

#endif // COV_COVPLAN_TRANSIT_COST_HPP
