// planner_lawnmower.hpp - the lawnmower baseline: legs at a fixed spacing, on
// both edges of the workspace and every `spacing` between, west to east; each
// edge strip is then covered by the plateau of the second leg, as inside an
// endless lawnmower. It ignores the map and the stop rule: it is done when its
// list of legs is flown.
//
// Order ([plan] lawnmower_order): "sequential" flies the legs west to east
// (the paper's baseline, the default). "interlaced" flies them in the order
// that costs the least path by Dubins turns at [plan] turn_radius_m, among
// sequential (either way) and the interlaced orders: every m-th leg in one
// direction, then back over the next class of skipped legs, ... (m = 2:
// every other leg, then back over the ones skipped), for every stride m up to
// one more than the first at which m legs apart are >= 2 turn radii, every
// first class and from either edge. At a spacing below twice the turn radius
// every sequential U-turn is a loop; a stride-m order turns m legs apart and
// loops at most m - 1 times, where it comes back. The order is fixed at the
// first decision, from where the vehicle is then. docs/planning-dubins.md.
#ifndef COV_COVPLAN_PLANNER_LAWNMOWER_HPP
#define COV_COVPLAN_PLANNER_LAWNMOWER_HPP

#include <vector>

#include "dubins.hpp"
#include "planner.hpp"

namespace cov {

/// The largest spacing (m) at which a lawnmower followed exactly reaches
/// w_avg (+0.006 for the workspace edges) on the default levels of the curve;
/// 0 if even touching tracks do not.
double ideal_lawnmower_spacing_m(const cov_curve_t *curve, const cov_objective_t &objective);

/// The legs' offsets (m, east) at spacing_m > 0: xmin, xmin + s, ..., and
/// xmax last (the last spacing may be narrower).
std::vector<double> lawnmower_offsets(double xmin_m, double xmax_m, double spacing_m);

/// The candidate orders of n legs (indices into the offsets): sequential west
/// to east first, then east to west; then for each stride m = 2..max_stride
/// (<= n) and first class c0 = 0..m-1, the interlaced order (the legs
/// i = c mod m for c = c0, c0 + 1, ... mod m, class by class, eastward, then
/// westward, ...) and its mirror (the same from the east edge).
std::vector<std::vector<int>> lawnmower_orders(int n, int max_stride);

/// The largest stride cheapest_lawnmower_order() tries: one more than the
/// smallest m with m * spacing_m >= 2 radius_m, at most n (1 for n < 2).
int interlace_max_stride(int n, double spacing_m, double radius_m);

/// The path (m) of flying the legs at offsets in `order` from the launch
/// position (x, y): to the first leg's nearer end, pointed at it, each leg's
/// length, and between legs the Dubins path at radius_m from one leg's end
/// to the next leg's nearer end (the way PlanCore hands legs out). Where the
/// vehicle ends is not counted back. radius_m > 0.
double lawnmower_path_m(const LegGeometry &legs, const std::vector<double> &offsets,
                        const std::vector<int> &order, double launch_x_m, double launch_y_m,
                        double radius_m);

/// The order of lawnmower_orders(n, interlace_max_stride(n, spacing, radius_m))
/// (n legs, spacing = offsets[1] - offsets[0]) with the least
/// lawnmower_path_m (the first on a tie), and that path in *path_m.
std::vector<int> cheapest_lawnmower_order(const LegGeometry &legs,
                                          const std::vector<double> &offsets, double launch_x_m,
                                          double launch_y_m, double radius_m, double *path_m);

class LawnmowerPlanner : public Planner {
  public:
    /// At ctx.lawn_spacing_m. Throws cov::ConfigError for an interlaced
    /// order with turn_radius_m <= 0.
    explicit LawnmowerPlanner(const PlanContext &ctx);
    PlanChoice decide(const PlanInput &in) override;
    double spacing_m() const { return spacing_m_; }

  protected:
    /// At spacing_m > 0, naming itself `name` in its reasons.
    LawnmowerPlanner(const PlanContext &ctx, double spacing_m, const char *name);

  private:
    double spacing_m_;
    const char *name_;
    std::vector<double> offsets_; ///< west to east
    std::vector<int> order_;      ///< indices into offsets_, fixed at the first decision
};

} // namespace cov

#endif // COV_COVPLAN_PLANNER_LAWNMOWER_HPP
