// planner_lawnmower.hpp - the lawnmower baseline: legs at a fixed spacing, on
// both edges of the workspace and every `spacing` between, west to east; each
// edge strip is then covered by the plateau of the second leg, as inside an
// endless lawnmower. It ignores the map and the stop rule: it is done when its
// list of legs is flown.
#ifndef COV_COVPLAN_PLANNER_LAWNMOWER_HPP
#define COV_COVPLAN_PLANNER_LAWNMOWER_HPP

#include "planner.hpp"

namespace cov {

/// The largest spacing (m) at which a lawnmower followed exactly reaches
/// w_avg (+0.006 for the workspace edges) on the default levels of the curve;
/// 0 if even touching tracks do not.
double ideal_lawnmower_spacing_m(const cov_curve_t *curve, const cov_objective_t &objective);

class LawnmowerPlanner : public Planner {
  public:
    /// At ctx.lawn_spacing_m.
    explicit LawnmowerPlanner(const PlanContext &ctx);
    PlanChoice decide(const PlanInput &in) override;
    double spacing_m() const { return spacing_m_; }

  protected:
    /// At spacing_m > 0, naming itself `name` in its reasons.
    LawnmowerPlanner(const PlanContext &ctx, double spacing_m, const char *name);

  private:
    double spacing_m_;
    const char *name_;
};

} // namespace cov

#endif // COV_COVPLAN_PLANNER_LAWNMOWER_HPP
