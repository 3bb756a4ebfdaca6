// planner.hpp - a track-selection strategy behind one interface.
//
// PlanCore (plan_core.hpp) is the strategy host: it owns the shared state (the
// pass scorer with its column cache and the drift feed-forward, the leg
// geometry, the track count and the stop rule) and asks its one Planner which
// leg comes next. A strategy chooses an offset; the host turns it into the leg
// and the PlanDecision. Strategies are built by make_planner() from the
// config's PlannerKind, parsed once (plan_types.hpp, plan_config.cpp).
//
// Strategies: adaptive (planner_adaptive.hpp, the paper's Sec. IV), lawnmower
// (planner_lawnmower.hpp) and overlap (planner_overlap.hpp).
//
// A strategy does no I/O, reads no clock and does not throw after
// construction; its constructor throws cov::ConfigError naming key and value.
#ifndef COV_COVPLAN_PLANNER_HPP
#define COV_COVPLAN_PLANNER_HPP

#include <cmath>
#include <memory>
#include <string>

#include "leg_clipper.hpp"
#include "leg_geometry.hpp"
#include "pass_scorer.hpp"
#include "plan_types.hpp"

namespace cov {

/// What a strategy decides on. The host has prepared the scorer for map and
/// reset its column cache.
struct PlanInput {
    const cov_grid_t *map = nullptr;
    double vehicle_x_m = 0, vehicle_y_m = 0; ///< survey frame (leg_geometry.hpp)
    double vehicle_heading_rad = NAN;        ///< from the survey heading, clockwise; NaN: unknown
    bool objective_met = false;              ///< the host's stop rule holds on map
    int tracks_planned = 0; ///< lines already chosen (the next is this index; a line the
                            ///< workspace cuts is one line and several tracks)
};

/// A strategy's answer: stop, or fly the leg at offset_m.
struct PlanChoice {
    bool done = false;
    double offset_m = 0;   ///< d (when !done)
    bool has_span = false; ///< a leg over span heading north (else the full leg
                           ///< from the end nearer the vehicle)
    LegSpan span;
    bool north = true;
    double path_m = 0;              ///< leg + transit (m; adaptive)
    std::string reason;             ///< why: the phase and its numbers
    double benefit_bits = 0;        ///< B(d) of the chosen d (adaptive)
    double predicted_area_mean = 0; ///< (33) left side of the chosen d (adaptive)
    int candidates = 0;             ///< candidates scored
};

/// What every strategy may use; all references outlive the strategy.
struct PlanContext {
    const PlanConfig &cfg;
    const cov_curve_t *curve;
    const LegGeometry &legs;
    const LegClipper &clip; ///< the spans and pieces of lines over the workspace
    PassScorer &scorer;
    double lawn_spacing_m; ///< the ideal lawnmower spacing (planner_lawnmower.hpp)
    double behind_m;       ///< a track's own nadir gap and ramp, left out of A(d) (m)
};

class Planner {
  public:
    virtual ~Planner() = default;
    /// The next leg, or done. Never throws.
    virtual PlanChoice decide(const PlanInput &in) = 0;
    /// The score a candidate at d_m would get now, with the strip A(d) of
    /// (33) as this strategy draws it (by default: everything west of
    /// d - behind_m, as for a first track). false if d is outside the grid.
    virtual bool score(const cov_grid_t *map, double d_m, bool north, PassScore *out);

  protected:
    explicit Planner(const PlanContext &ctx) : ctx_(ctx) {}
    /// score() with the strip x in (x_from_m, centre of d's column - behind_m].
    bool score_behind(const cov_grid_t *map, double d_m, bool north, double x_from_m,
                      PassScore *out);
    PlanContext ctx_;
};

/// The strategy for kind. Throws cov::ConfigError for a kind it does not know.
std::unique_ptr<Planner> make_planner(PlannerKind kind, const PlanContext &ctx);

} // namespace cov

#endif // COV_COVPLAN_PLANNER_HPP
