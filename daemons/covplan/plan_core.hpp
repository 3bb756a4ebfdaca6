// plan_core.hpp - the track planner (covplan's core): the host of one planning
// strategy and the state the strategies share.
//
// Functional core: no I/O, no clock. After each track (GPS fix, smoothed
// window folded, map mirrored) the caller asks decide() for the next track.
//
// PlanCore owns what every strategy uses, and one strategy (planner.hpp):
//   - the leg geometry (leg_geometry.hpp: legs at the survey heading across
//     the workspace's survey-frame extent, run_in_m beyond it at both ends,
//     starting at the end nearer the vehicle), and the frame: the strategies
//     work in the survey frame (x cross-track, y along-track), decide()
//     converts the vehicle's position into it and the leg's end points out of
//     it; observe_trajectory() converts the smoothed samples;
//   - the clipping of each chosen line to the workspace (outer ring and
//     keep-out holes): a line cut into several pieces becomes several tracks,
//     handed out by the next decisions in the order of travel before the
//     strategy is asked again (the transit between them is the helm's, counted
//     in the path like any other);
//   - the pass scorer (pass_scorer.hpp: B(d), the (33) strip mean, its
//     per-decision column cache) with the drift feed-forward
//     (drift_model.hpp), fed by observe_trajectory();
//   - the track count and the last leg handed out;
//   - the stop rule: "expectation" holds when (17) holds (the paper);
//     "confident" when the lower bound on the actual workspace mean that holds
//     with probability >= confidence (criteria.h, cov_criteria_confident_mean)
//     exceeds w_avg. Both also report (16). Evaluated per tile, only the
//     tiles changed since the previous decision (criteria_cache.h), with the
//     full evaluation's doubles. The adaptive strategy stops on it;
//     the baselines fly their list of legs.
// The strategy, chosen by PlanConfig::planner (make_planner()), picks the
// offset: adaptive (planner_adaptive.hpp: eqs. 32-33, gap revisits, the
// cleanup), lawnmower (planner_lawnmower.hpp) or overlap
// (planner_overlap.hpp).
//
// Reporting (core_status.hpp): the constructor throws cov::ConfigError naming
// the key and the value; decide() returns its decision by value; nothing else
// throws.
#ifndef COV_COVPLAN_PLAN_CORE_HPP
#define COV_COVPLAN_PLAN_CORE_HPP

#include <memory>
#include <string>
#include <vector>

#include "leg_clipper.hpp"
#include "leg_geometry.hpp"
#include "libcov/cov.h"
#include "libcov/handles.hpp"
#include "pass_scorer.hpp"
#include "plan_types.hpp"
#include "planner.hpp"
#include "transit_cost.hpp"

namespace cov {

class PlanCore {
  public:
    /// Throws cov::ConfigError naming the bad key and value.
    explicit PlanCore(const PlanConfig &cfg);
    /// For callers without exceptions: nullptr and *err (the ConfigError's
    /// message) on a bad config.
    static std::unique_ptr<PlanCore> create(const PlanConfig &cfg); ///< throws ConfigError
    ~PlanCore();
    PlanCore(const PlanCore &) = delete;
    PlanCore &operator=(const PlanCore &) = delete;

    /// Next track given the current map (the mirror) and the vehicle position
    /// (local frame, m); the decision's end points are in the local frame.
    PlanDecision decide(const cov_grid_t *map, double vehicle_x_m, double vehicle_y_m);

    /// Bring the criteria of the map (the mirror) up to date between
    /// decisions, so that decide() evaluates only the tiles changed since;
    /// changes no decision (the criteria cache gives the same doubles
    /// whatever it evaluated before). For a mirror whose tiles are compressed
    /// as they arrive: a decision would otherwise inflate every tile changed
    /// since the last one (thousands on a 2 km survey). The first call also
    /// rasterises the workspace region (~0.3 s for 17.6 M cells), which the
    /// first decision would do otherwise.
    void refresh(const cov_grid_t *map);

    /// B(d) and the predicted (33) mean for one offset, as decide() computes
    /// them now (tests compare with a brute-force evaluation). heading_north:
    /// the direction of travel. Returns false if d is outside the grid.
    bool evaluate(const cov_grid_t *map, double d_m, bool heading_north, double *benefit_bits,
                  double *area_mean, double *area_cells);

    /// The predicted cross-track std at distance s along a leg (no drift
    /// observations yet: the dead-reckoning model).
    double sigma_at(double s_m) const { return scorer_.drift().sigma_at(s_m); }
    /// Feed the smoothed trajectory of the track just flown (samples of its
    /// window, local frame). Updates the drift model of that direction.
    void observe_trajectory(const std::vector<cov_pose_sample_t> &smoothed);
    /// Predicted mean offset and std of the actual path from the commanded
    /// line, for a direction, at along-track band b (0..bands-1).
    double drift_offset_m(bool north, int band) const;
    double drift_sigma_m(bool north, int band) const;
    /// Leg spacing of the lawnmower baseline: the largest spacing at which a
    /// lawnmower followed exactly reaches w_avg (desired coverage).
    double lawnmower_spacing_m() const { return lawn_spacing_m_; }
    double overlap_spacing_m() const;
    /// Distance behind a track excluded from A(d) (m).
    double behind_m() const { return behind_m_; }
    int tracks_planned() const { return tracks_; }
    /// Tiles whose criteria the latest decision (or refresh) evaluated.
    size_t criteria_tiles_recomputed() const;
    const PlanConfig &config() const { return cfg_; }
    const cov_region_t *region() const { return scorer_.region(); }

  private:
    void judge(const cov_grid_t *map, PlanDecision *d);
    void hand_out(PlanDecision *d, const PlannedLeg &leg);
    bool next_piece(PlanDecision *d);

    PlanConfig cfg_;
    CurvePtr curve_;
    WorkspacePtr ws_;
    LegGeometry legs_;
    LegClipper clip_;
    PassScorer scorer_;
    /// The stop rule's criteria, per tile: a decision recomputes only the tiles
    /// the map changed since the previous one (criteria_cache.h), bit for bit
    /// the full evaluation.
    CriteriaCachePtr criteria_;
    double lawn_spacing_m_ = 0, behind_m_ = 0;
    std::unique_ptr<Planner> planner_;
    int tracks_ = 0;
    double last_offset_ = 0; ///< offset of the last track handed out
    bool have_last_ = false;
    bool last_north_ = true;
    LegSpan last_span_;            ///< span of the last track handed out
    int choices_ = 0;              ///< lines the strategy chose (a cut line gives several tracks)
    std::vector<LegSpan> pending_; ///< the rest of the last line's pieces, in flying order
    double pending_offset_ = 0;    ///< their offset
};

} // namespace cov

#endif // COV_COVPLAN_PLAN_CORE_HPP
