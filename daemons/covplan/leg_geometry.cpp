// leg_geometry.cpp - see leg_geometry.hpp.
#include "leg_geometry.hpp"

#include <cmath>

namespace cov {

LegGeometry::LegGeometry(double xmin_m, double ymin_m, double xmax_m, double ymax_m,
                         double run_in_m)
    : xmin_(xmin_m), ymin_(ymin_m), xmax_(xmax_m), ymax_(ymax_m), run_in_(run_in_m) {}

bool LegGeometry::heads_north_from(double vy_m) const {
    return std::fabs(vy_m - south_end_m()) <= std::fabs(vy_m - north_end_m());
}

PlannedLeg LegGeometry::leg_at(double offset_m, double vy_m) const {
    PlannedLeg l;
    l.north = heads_north_from(vy_m);
    l.offset_m = offset_m;
    l.start_x_m = l.end_x_m = offset_m;
    l.start_y_m = l.north ? south_end_m() : north_end_m();
    l.end_y_m = l.north ? north_end_m() : south_end_m();
    return l;
}

double LegGeometry::snap_m(const cov_grid_config_t &g, double x_m) {
    return g.origin_x_m + (std::floor((x_m - g.origin_x_m) / g.cell_m) + 0.5) * g.cell_m;
}

std::vector<double> LegGeometry::offsets(const cov_grid_config_t &g, double lo_m, double hi_m,
                                         double step_m) {
    std::vector<double> out;
    // accumulated (not lo + i * step): the chosen offsets, and so the goldens, depend on these
    // doubles
    for (double off = lo_m; off <= hi_m + 1e-9; off += step_m)
        out.push_back(snap_m(g, off));
    return out;
}

} // namespace cov
