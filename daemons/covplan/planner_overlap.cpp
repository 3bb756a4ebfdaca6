// planner_overlap.cpp - see planner_overlap.hpp.
#include "planner_overlap.hpp"

#include <algorithm>

namespace cov {

double overlap_spacing_m(double lawn_spacing_m, double overlap_drift_m) {
    return std::max(lawn_spacing_m - 2.0 * overlap_drift_m, 0.25 * lawn_spacing_m);
}

OverlapPlanner::OverlapPlanner(const PlanContext &ctx)
    : LawnmowerPlanner(ctx, overlap_spacing_m(ctx.lawn_spacing_m, ctx.cfg.overlap_drift_m),
                       "overlap") {}

} // namespace cov
