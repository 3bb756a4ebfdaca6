// planner_factory.cpp - PlannerKind -> strategy, and the Planner defaults.
#include <cmath>
#include <string>

#include "cov/common/core_status.hpp"
#include "planner.hpp"
#include "planner_adaptive.hpp"
#include "planner_lawnmower.hpp"
#include "planner_overlap.hpp"

namespace cov {

bool Planner::score(const cov_grid_t *map, double d_m, bool north, PassScore *out) {
    return score_behind(map, d_m, north, -INFINITY, out);
}

bool Planner::score_behind(const cov_grid_t *map, double d_m, bool north, double x_from_m,
                           PassScore *out) {
    if (!ctx_.scorer.prepare(map))
        return false;
    const cov_grid_config_t &g = ctx_.scorer.grid();
    const double x_to_m = LegGeometry::snap_m(g, d_m) - ctx_.behind_m;
    return ctx_.scorer.score(map, d_m, north, x_from_m, x_to_m, out);
}

std::unique_ptr<Planner> make_planner(PlannerKind kind, const PlanContext &ctx) {
    switch (kind) {
    case PlannerKind::kAdaptive:
        return std::make_unique<AdaptivePlanner>(ctx);
    case PlannerKind::kLawnmower:
        return std::make_unique<LawnmowerPlanner>(ctx);
    case PlannerKind::kOverlap:
        return std::make_unique<OverlapPlanner>(ctx);
    }
    throw ConfigError("[plan] planner = " + std::to_string(static_cast<int>(kind)) +
                      ": not a planner kind (allowed: adaptive, lawnmower, overlap)");
}

} // namespace cov
