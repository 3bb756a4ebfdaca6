// plan_types.hpp - the planner's configuration and decision, shared by PlanCore,
// its strategies (planner.hpp) and the callers that build a PlanConfig.
#ifndef COV_COVPLAN_PLAN_TYPES_HPP
#define COV_COVPLAN_PLAN_TYPES_HPP

#include <string>
#include <vector>

#include "libcov/cov.h"

namespace cov {

enum class PlannerKind { kAdaptive, kLawnmower, kOverlap };
enum class StopRule { kExpectation, kConfident };
/// The baselines' order of legs (planner_lawnmower.hpp).
enum class LawnmowerOrder { kSequential, kInterlaced };
/// How the adaptive planner ranks the candidates that meet (33): by B(d)
/// (eq. 32, the paper) or by B(d) per metre of path (leg + transit).
enum class SelectRule { kMaxBenefit, kPerMetre };

const char *planner_name(PlannerKind k);
/// false (and *k unchanged) if s is not a planner name.
bool parse_planner(const std::string &s, PlannerKind *k);
/// The planner named s; throws cov::ConfigError naming s and the allowed names.
PlannerKind planner_from_name(const std::string &s);
const char *stop_rule_name(StopRule r);
bool parse_stop_rule(const std::string &s, StopRule *r);
const char *lawnmower_order_name(LawnmowerOrder o);
bool parse_lawnmower_order(const std::string &s, LawnmowerOrder *o);
const char *select_rule_name(SelectRule r);
bool parse_select_rule(const std::string &s, SelectRule *r);

struct PlanConfig {
    PlannerKind planner = PlannerKind::kAdaptive;
    StopRule stop_rule = StopRule::kExpectation;
    double confidence = 0.95; ///< for StopRule::kConfident
    cov_objective_t objective{0.9, 0.95, 0.95, 0.985};
    std::vector<double> workspace_xy_m;          ///< polygon, local metres (x0,y0,x1,y1,...)
    std::vector<std::vector<double>> holes_xy_m; ///< keep-out rings, the same layout
    /// the legs' compass heading (rad, clockwise from north; folded into [0, pi):
    /// legs are flown either way); the callers that read [map] pass
    /// survey_heading_deg or the workspace's long axis (map_config.hpp)
    double survey_heading_rad = 0.0;
    std::string curve = "cobble-10m"; ///< seabed curve assumed for planning
    double run_in_m = 20.0;           ///< leg extension beyond the box at each end
    double sigma0_m = 2.0;            ///< predicted cross-track std at the start of a leg
    double sigma_growth = 0.005;      ///< its growth per metre along the leg (m/m)
    double candidate_step_m = 2.0;    ///< coarse candidate spacing
    double gap_margin = 0.02;         ///< a column below w_avg - this is a gap
    double gap_min_width_m = 5.0;     ///< narrower gaps are left to the cleanup
    int max_tracks = 40;              ///< hard stop
    double overlap_drift_m = 6.0;     ///< overlap baseline: worst expected drift per side
    LawnmowerOrder lawnmower_order = LawnmowerOrder::kSequential; ///< the baselines' leg order
    /// the vehicle's minimum turn radius (1.5 m/s at 6 deg/s): lawnmower order, transit cost, m
    double turn_radius_m = 14.3;
    int eval_row_step = 4; ///< rows skipped when predicting (speed)
    /// along-track rows a candidate reads at most: a longer leg reads every
    /// n-th row (the smallest n that fits; speed: a 2 km leg's decision; 0: all)
    int max_scan_rows = 1024;
    /// the scorer's column cache at most (MiB; 0 = no limit): speed, never a decision
    double scorer_cache_mb = 128.0;
    SelectRule select = SelectRule::kMaxBenefit; ///< adaptive: rank by B or B per metre
    bool partial_legs = false; ///< gap revisits and the cleanup fly only the gap's extent
};

struct PlanDecision {
    bool done = false;          ///< stop: objective met (or max_tracks / baseline list done)
    bool objective_met = false; ///< the stop rule holds
    int track_index = -1;       ///< 0, 1, ... of the returned track
    double start_x_m = 0, start_y_m = 0, end_x_m = 0, end_y_m = 0;
    double offset_m = 0; ///< d: the leg's cross-track offset (survey frame, leg_geometry.hpp)
    std::string reason;
    double predicted_area_mean = 0; ///< (33) left side for the chosen d (adaptive)
    double benefit_bits = 0;        ///< B(d) for the chosen d (adaptive)
    int candidates = 0;             ///< candidates evaluated
    cov_criteria_t criteria{};      ///< (16), (17) of the map decided on
    double confident_mean = 0;      ///< the confident lower bound of the map
};

} // namespace cov

#endif // COV_COVPLAN_PLAN_TYPES_HPP
