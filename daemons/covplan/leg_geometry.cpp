// leg_geometry.cpp - see leg_geometry.hpp.
#include "leg_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace cov {

double survey_axis_rad(double heading_rad) {
    if (!std::isfinite(heading_rad))
        return 0.0;
    double h = std::fmod(heading_rad, M_PI);
    if (h < 0)
        h += M_PI;
    return h >= M_PI ? 0.0 : h;
}

LegGeometry::LegGeometry(double xmin_m, double ymin_m, double xmax_m, double ymax_m,
                         double run_in_m, double heading_rad)
    : xmin_(xmin_m), ymin_(ymin_m), xmax_(xmax_m), ymax_(ymax_m), run_in_(run_in_m) {
    frame_.origin_x_m = 0.0;
    frame_.origin_y_m = 0.0;
    frame_.heading_rad = heading_rad;
}

LegGeometry LegGeometry::of_workspace(const cov_workspace_t *ws, double heading_rad,
                                      double run_in_m) {
    const cov_survey_frame_t f{0.0, 0.0, heading_rad};
    double s0 = 0, s1 = 0, c0 = 0, c1 = 0;
    cov_workspace_survey_extent(ws, &f, &s0, &s1, &c0, &c1);
    return LegGeometry(c0, s0, c1, s1, run_in_m, heading_rad);
}

void LegGeometry::to_local(double c_m, double s_m, double *x_m, double *y_m) const {
    cov_survey_to_local(&frame_, s_m, c_m, x_m, y_m);
}

void LegGeometry::from_local(double x_m, double y_m, double *c_m, double *s_m) const {
    cov_survey_from_local(&frame_, x_m, y_m, s_m, c_m);
}

PlannedLeg LegGeometry::leg_to_local(const PlannedLeg &l) const {
    PlannedLeg out = l;
    to_local(l.offset_m, l.start_y_m, &out.start_x_m, &out.start_y_m);
    to_local(l.offset_m, l.end_y_m, &out.end_x_m, &out.end_y_m);
    return out;
}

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
