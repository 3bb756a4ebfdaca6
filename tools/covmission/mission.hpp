// mission.hpp - one closed-loop survey mission in one process on a virtual
// clock: simulator + navigation + coverage map + planner cores, deterministic
// for a seed. Used by covmission, by covreplay's checks and by the tests.
//
// Besides the estimated map (covmap's core fed filtered NAV and smoothed
// windows, Sec. II-E), three evaluation maps are built as in Fig. 1 of the
// paper: DESIRED (the planned tracks followed exactly), BELIEVED (the filtered
// path treated as certain), ACTUAL (looks from the true path). Only the
// evaluator reads TRUTH.
//
// Message loss (MissionConfig::drop_nav / drop_tiles, drawn from generators
// seeded by the mission seed): that fraction of the NAV messages from the
// navigation core to the estimated map core, and of the COVERAGE_TILE
// messages and COVERAGE_RESYNC requests between the map core and the
// planner's mirror, is dropped. The log still records everything published.
// After every COVERAGE_STATUS the mirror compares its tile versions with the
// status table and asks for the tiles it lacks (coverage_resync_t); the map
// core answers at once with a publication of just those (itself lossy); up to
// kRepairRounds rounds per status, kDecisionRepairRounds before a decision.
// The planner decides only on an exact mirror (checked bit for bit against
// the map core); otherwise the decision waits for the next status that makes
// the mirror exact.
#ifndef COV_COVMISSION_MISSION_HPP
#define COV_COVMISSION_MISSION_HPP

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "covnav/nav_core.hpp"
#include "covnav/nav_report.hpp"
#include "covsim/sim_core.hpp"
#include "libcov/handles.hpp"
#include "map_core.hpp"
#include "mission_sequencer.hpp"
#include "plan_core.hpp"

namespace cov {

struct MissionConfig {
    sim::SimParams sim;
    nav::NavParams nav;
    GeoOrigin origin;
    MapConfig map;
    PlanConfig plan;
    SequencerConfig sequencer;         ///< when the planner decides ([plan] no_window_timeout_s)
    double max_mission_s = 6 * 3600.0; ///< safety stop (simulated time)
    std::string log_path;              ///< LCM log of every channel ("" = none)
    std::vector<std::string> log_channels; ///< only these in the log (empty: every channel)
    double drop_nav = 0.0;   ///< fraction of NAV lost between nav and the estimated map, [0, 1)
    double drop_tiles = 0.0; ///< fraction of COVERAGE_TILE / COVERAGE_RESYNC lost, [0, 1)
};

/// Message loss and per-tile repair figures of one mission.
struct MissionLoss {
    double drop_nav = 0, drop_tiles = 0;
    int64_t nav_sent = 0, nav_dropped = 0;     ///< NAV to the estimated map core
    int64_t tiles_sent = 0, tiles_dropped = 0; ///< COVERAGE_TILE to the mirror
    int64_t statuses = 0;                      ///< COVERAGE_STATUS (never dropped)
    int64_t gaps_detected = 0;                 ///< loss events the mirror saw (seq, batch, status)
    int64_t tiles_missing_detected = 0;        ///< tiles found missing / stale against a table
    int64_t repair_requests = 0, requests_dropped = 0, full_requests = 0;
    int64_t tiles_requested = 0;      ///< tiles named in requests that arrived
    int64_t tiles_repaired = 0;       ///< missing tiles received afterwards
    int64_t tiles_cleared = 0;        ///< tiles the mirror reset because a table dropped them
    int64_t repair_publications = 0;  ///< map publications answering a request
    int64_t inexact_after_status = 0; ///< statuses after which the rounds did not converge
    int64_t max_table_bytes = 0;      ///< largest status tile table (encoded)
    int decisions = 0;
    int decisions_on_exact_mirror = 0;  ///< the mirror's exact() verdict
    int decisions_mirror_equal_map = 0; ///< checked: mirror == map core, bit for bit
    int decisions_deferred = 0;         ///< waited for a status (mirror not exact)
    bool final_exact = false;           ///< the mirror equals the final map (after repair)
};

struct MissionTrack {
    int64_t id = 0;
    double start_x_m, start_y_m, end_x_m, end_y_m;
    std::string reason;
    int64_t utime = 0;
    double wall_s = 0; ///< wall-clock seconds from the start of the run to the decision
};

struct MissionResult {
    std::string planner, stop_rule;
    uint64_t seed = 0;
    bool complete = false; ///< the planner declared the objective met / plan flown
    std::string end_reason;
    int tracks = 0;
    double path_length_m = 0, mission_time_s = 0, wall_time_s = 0;
    // the path report (path_report.hpp): the true path while on a leg (from
    // the capture of its start to its end: VEHICLE mode ON_TRACK), the rest,
    // the ideal-spacing lawnmower's Dubins path, path_length_m / that
    double survey_m = 0, transit_m = 0, ideal_lawnmower_m = 0, efficiency = 0;
    double cov_desired = 0, cov_believed = 0, cov_estimated = 0, cov_actual = 0; // (17) means
    double c16_estimated = 0, c16_actual = 0;                                    // (16) fractions
    double confident_estimated = 0; // confident lower bound of the final map
    double max_track_deviation_m = 0, max_nav_error_m = 0;
    double planner_ms_mean = 0, planner_ms_max = 0;
    std::vector<double> planner_ms_each; ///< every decision's wall time, in order (ms)
    // honesty per cell (workspace cells, criterion-16 level w_thresh, probability p2):
    double claimed16_frac = 0;   ///< cells whose estimate has P(W >= w_thresh) >= p2
    double overclaim16_frac = 0; ///< of all cells: estimate claims >= p2, the actual map has < p2
    double overclaim16_of_claimed = 0; ///< the same, as a fraction of the claimed cells
    double p16_excess_mean = 0; ///< mean over cells of max(0, P_est - P_act) of W >= w_thresh
    MissionLoss loss;
    nav::NavReportTotals nav; ///< fixes, surfacings' NIS, windows' NEES against the truth
    std::vector<MissionTrack> track_list;
    int64_t log_events = 0;
};

class Mission {
  public:
    explicit Mission(const MissionConfig &cfg);
    ~Mission();
    /// Run to completion. Throws std::runtime_error (cov::ConfigError for the
    /// path report's reference, path_report.hpp) on a set-up failure.
    MissionResult run();

    // the maps after run() (owned by the mission)
    const cov_grid_t *estimated() const;
    const cov_grid_t *believed() const;
    const cov_grid_t *actual() const;
    const cov_grid_t *desired() const { return desired_.get(); }
    const cov_region_t *region() const;
    /// Every GPS fix and every smoothed window's NEES (after run()).
    const nav::NavReport &nav_report() const;
    /// True path (x, y) samples at 1 Hz and the filtered NAV path at 1 Hz.
    const std::vector<std::pair<double, double>> &true_path() const { return true_path_; }
    const std::vector<std::pair<double, double>> &nav_path() const { return nav_path_; }
    /// Snapshot of the estimated map after each folded track (Fig. 9), with the
    /// true path length at that moment.
    struct Snapshot {
        GridPtr grid;
        size_t true_path_len;
        int track;
    };
    const std::vector<Snapshot> &snapshots() const { return snapshots_; }
    /// The tracks commanded, in order (after run()).
    const std::vector<MissionTrack> &tracks() const { return tracks_; }
    void keep_snapshots(bool on) { keep_snapshots_ = on; }

  private:
    struct Impl;
    void create_cores();          ///< the cores, the log, the result's header
    int64_t fly(int64_t t_start); ///< the closed loop; returns the end time, us
    void build_desired();         ///< the DESIRED map from the commanded tracks
    void evaluate();              ///< criteria and per-cell honesty of the maps
    void evaluate_honesty();
    void report_path(); ///< survey / transit / efficiency (path_report.hpp)
    std::unique_ptr<Impl> impl_;
    MissionConfig cfg_;
    GridPtr desired_;
    std::vector<std::pair<double, double>> true_path_, nav_path_;
    std::vector<Snapshot> snapshots_;
    std::vector<MissionTrack> tracks_;
    bool keep_snapshots_ = false;
};

} // namespace cov

#endif // COV_COVMISSION_MISSION_HPP
