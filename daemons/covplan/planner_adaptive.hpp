// planner_adaptive.hpp - the paper's planner (Sec. IV): the next leg maximises
// the expected information B(d) (eqs. 30, 32) under the no-gap constraint (33).
//
// For candidate offsets d the scorer (pass_scorer.hpp) predicts the map after
// a pass along d under the drift model and evaluates
//   B(d)  = expected entropy reduction summed over the cells the pass looks at,
//   A(d)  = the strip of workspace cells between the previous sweep track and
//           the new one: x in (d_prev - behind_m, d - behind_m] (all cells west
//           of d - behind_m for the first track); behind_m spans a track's own
//           nadir gap and ramp, which the next track covers (Fig. 8),
//   (33)    predicted mean confidence over A(d) >= w_avg.
//
// Each decision runs in one phase, chosen in this order:
//   kGapRevisit   a band of columns behind the frontier (mean below
//                 w_avg - gap_margin, at least gap_min_width_m wide) that
//                 smoothing revealed: the d whose pass best fills it;
//   kSweep        the feasible d ahead of the frontier with the largest B(d);
//   kSweepRelaxed no d ahead meets (33): the one whose strip comes closest;
//   kCleanup      the sweep has passed the east edge (or found nothing): the d
//                 with the largest B(d) anywhere.
// With partial_legs, a gap revisit flies only the gap's along-track extent
// (the rows where the gap's columns are below w_avg) and the cleanup only the
// rows where the columns within the curve's reach of d are below w_avg, plus
// run_in_m at both ends (leg_geometry.hpp); (33) and B(d) are then taken over
// those rows only. The sweep flies full legs. With select = per_metre the
// candidates are ranked by B(d) / (leg length + transit from the vehicle,
// transit_cost.hpp) instead of B(d), under the same (33).
// Sweep phases advance the frontier from the workspace edge nearer the vehicle
// at the first decision: x increasing from the west edge, as in the paper, or
// its mirror image from the east edge (A(d) is then x in (d + behind_m,
// d_prev + behind_m], gaps are looked for east of the frontier). The sweep
// ends when its strips reach the far edge or no candidate ahead adds
// information. The strategy stops when the host's stop rule holds, at
// max_tracks, or when no d adds information.
#ifndef COV_COVPLAN_PLANNER_ADAPTIVE_HPP
#define COV_COVPLAN_PLANNER_ADAPTIVE_HPP

#include <vector>

#include "gap_columns.hpp"
#include "planner.hpp"
#include "transit_cost.hpp"

namespace cov {

/// behind_m for a curve: where it first reaches w_avg (nadir gap and ramp)
/// plus 2 sigma0 (m).
double no_gap_behind_m(const cov_curve_t *curve, double w_avg, double sigma0_m);

class AdaptivePlanner : public Planner {
  public:
    explicit AdaptivePlanner(const PlanContext &ctx);
    PlanChoice decide(const PlanInput &in) override;
    bool score(const cov_grid_t *map, double d_m, bool north, PassScore *out) override;

    enum class Phase { kGapRevisit, kSweep, kSweepRelaxed, kCleanup };
    /// A scored candidate offset.
    struct Cand {
        double d = 0;          ///< offset (m)
        double B = 0;          ///< B(d) (bits)
        double area = 0;       ///< predicted mean over A(d) (or over the gap)
        bool feasible = false; ///< (33) holds
        LegSpan span;          ///< the rows the leg covers
        bool north = true;     ///< its direction (from the end nearer the vehicle)
        double path_m = 0;     ///< leg + transit (m)
    };
    /// The ranking value of c under rule: B, or B per metre of path.
    static double value(const Cand &c, SelectRule rule);
    /// The candidate with the largest value under rule (the first of equals),
    /// among the feasible ones if asked; nullptr if there is none.
    static const Cand *max_value(const std::vector<Cand> &cs, bool feasible_only, SelectRule rule);

  private:
    /// One decision: the map, the direction, the phase and its gap.
    struct Round {
        const cov_grid_t *map = nullptr;
        Phase phase = Phase::kSweep;
        double gap_lo = 0, gap_hi = 0; ///< kGapRevisit: the gap's x extent (m)
        bool gap_rows = false;         ///< kGapRevisit, partial: the gap's y extent is known
        double gap_y0 = 0, gap_y1 = 0; ///< ... (m)
        TransitPose vehicle;           ///< where the vehicle is, for the transit
        int candidates = 0;
    };
    Cand eval(Round *r, double d_m);
    Strip sweep_strip(double d_m) const;
    void choose_direction(double vehicle_x_m);
    LegSpan span_for(Round *r, double d_m, Strip *a) const;
    const Cand *pick(const std::vector<Cand> &cs, bool feasible_only) const;
    const Cand *gap_choice(const std::vector<Cand> &cs) const;
    std::vector<Cand> eval_all(Round *r, const std::vector<double> &offsets);
    bool find_gap(const cov_grid_t *map, Round *r, double *centre_m);
    const Cand *first_choice(Round *r, std::vector<Cand> *cands);
    Cand refine(Round *r, const Cand &best);
    void advance_frontier(const Round &r, double d_m);
    static std::string reason(const Round &r, const Cand &c);

    double reach_m_;
    double frontier_ = 0; ///< offset of the last sweep track
    bool have_frontier_ = false;
    bool sweep_done_ = false;
    int dir_ = 1;            ///< +1: the sweep advances to larger x, -1 to smaller
    bool dir_set_ = false;   ///< chosen at the first decision
    GapColumns gap_columns_; ///< the gap search's column sums, kept across decisions
};

} // namespace cov

#endif // COV_COVPLAN_PLANNER_ADAPTIVE_HPP
