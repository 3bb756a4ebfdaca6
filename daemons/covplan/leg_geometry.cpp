// leg_geometry.cpp - see leg_geometry.hpp.
#include "leg_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace cov {

LegGeometry::LegGeometry(double xmin_m, double ymin_m, double xmax_m, double ymax_m,
                         double run_in_m)
    : xmin_(xmin_m), ymin_(ymin_m), xmax_(xmax_m), ymax_(ymax_m), run_in_(run_in_m) {}

LegSpan LegGeometry::span_over(double y_lo_m, double y_hi_m) const {
    if (!(y_lo_m <= y_hi_m))
        return full_span();
    return LegSpan{std::max(south_end_m(), y_lo_m - run_in_),
                   std::min(north_end_m(), y_hi_m + run_in_)};
}

bool LegGeometry::heads_north(const LegSpan &span, double vy_m) {
    return std::fabs(vy_m - span.y0_m) <= std::fabs(vy_m - span.y1_m);
}

PlannedLeg LegGeometry::leg_at(double offset_m, double vy_m) const {
    return leg_on(offset_m, full_span(), heads_north_from(vy_m));
}

PlannedLeg LegGeometry::leg_on(double offset_m, const LegSpan &span, bool north) {
    PlannedLeg l;
    l.north = north;
    l.offset_m = offset_m;
    l.start_x_m = l.end_x_m = offset_m;
    l.start_y_m = north ? span.y0_m : span.y1_m;
    l.end_y_m = north ? span.y1_m : span.y0_m;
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
