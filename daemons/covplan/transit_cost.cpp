// transit_cost.cpp - see transit_cost.hpp.
#include "transit_cost.hpp"

#include <cmath>

#include "dubins.hpp"

namespace cov {

double transit_cost_m(const TransitPose &from, const TransitPose &to, double turn_radius_m) {
    const double dx = to.x_m - from.x_m, dy = to.y_m - from.y_m;
    // an unknown heading starts along the bearing: no turn is counted there
    const double start_heading = std::isfinite(from.heading_rad)
                                     ? from.heading_rad
                                     : (std::hypot(dx, dy) > 0.0 ? std::atan2(dx, dy) : 0.0);
    if (!(turn_radius_m > 0.0))
        return std::hypot(dx, dy);
    const Pose2 a{from.x_m, from.y_m, start_heading};
    const Pose2 b{to.x_m, to.y_m, to.heading_rad};
    return dubins_shortest(a, b, turn_radius_m).length_m;
}

} // namespace cov
