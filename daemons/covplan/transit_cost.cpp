// transit_cost.cpp - see transit_cost.hpp.
#include "transit_cost.hpp"

#include <cmath>

namespace cov {

namespace {

/// |a| wrapped to [0, pi].
double turn_rad(double a) {
    const double w = std::remainder(a, 2.0 * M_PI);
    return std::fabs(w);
}

} // namespace

double transit_cost_m(const TransitPose &from, const TransitPose &to, double turn_radius_m) {
    const double dx = to.x_m - from.x_m, dy = to.y_m - from.y_m;
    const double dist = std::hypot(dx, dy);
    const bool known = std::isfinite(from.heading_rad);
    if (dist < 1e-9)
        return known ? turn_radius_m * turn_rad(to.heading_rad - from.heading_rad) : 0.0;
    const double bearing = std::atan2(dx, dy);
    const double turns =
        (known ? turn_rad(bearing - from.heading_rad) : 0.0) + turn_rad(to.heading_rad - bearing);
    return dist + turn_radius_m * turns;
}

} // namespace cov
