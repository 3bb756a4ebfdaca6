// planner_overlap.hpp - the overlap baseline: the lawnmower with its spacing
// narrowed by twice the worst expected drift per side (overlap_drift_m), never
// below a quarter of the ideal spacing, so that drift of that size leaves no
// gap.
#ifndef COV_COVPLAN_PLANNER_OVERLAP_HPP
#define COV_COVPLAN_PLANNER_OVERLAP_HPP

#include "planner_lawnmower.hpp"

namespace cov {

/// The overlap spacing (m) for an ideal lawnmower spacing and a drift per side.
double overlap_spacing_m(double lawn_spacing_m, double overlap_drift_m);

class OverlapPlanner : public LawnmowerPlanner {
  public:
    explicit OverlapPlanner(const PlanContext &ctx);
};

} // namespace cov

#endif // COV_COVPLAN_PLANNER_OVERLAP_HPP
