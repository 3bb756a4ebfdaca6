// mission.hpp - one closed-loop survey mission in one process on a virtual
// clock: simulator + navigation + coverage map + planner cores, deterministic
// for a seed. Used by covmission, by covreplay's checks and by the tests.
//
// Besides the estimated map (covmap's core fed filtered NAV and smoothed
// windows, Sec. II-E), three evaluation maps are built as in Fig. 1 of the
// paper: DESIRED (the planned tracks followed exactly), BELIEVED (the filtered
// path treated as certain), ACTUAL (looks from the true path). Only the
// evaluator reads TRUTH.
#ifndef COV_COVMISSION_MISSION_HPP
#define COV_COVMISSION_MISSION_HPP

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "covnav/nav_core.hpp"
#include "covsim/sim_core.hpp"
#include "map_core.hpp"
#include "plan_core.hpp"

namespace cov {

struct MissionConfig {
    sim::SimParams sim;
    nav::NavParams nav;
    GeoOrigin origin;
    MapConfig map;
    PlanConfig plan;
    double max_mission_s = 6 * 3600.0;  ///< safety stop (simulated time)
    std::string log_path;               ///< LCM log of every channel ("" = none)
};

struct MissionTrack {
    int64_t id = 0;
    double start_x_m, start_y_m, end_x_m, end_y_m;
    std::string reason;
    int64_t utime = 0;
};

struct MissionResult {
    std::string planner, stop_rule;
    uint64_t seed = 0;
    bool complete = false;             ///< the planner declared the objective met / plan flown
    std::string end_reason;
    int tracks = 0;
    double path_length_m = 0, mission_time_s = 0, wall_time_s = 0;
    double cov_desired = 0, cov_believed = 0, cov_estimated = 0, cov_actual = 0;  // (17) means
    double c16_estimated = 0, c16_actual = 0;  // (16) fractions
    double confident_estimated = 0;            // confident lower bound of the final map
    double max_track_deviation_m = 0, max_nav_error_m = 0;
    double planner_ms_mean = 0, planner_ms_max = 0;
    std::vector<MissionTrack> track_list;
    int64_t log_events = 0;
};

class Mission {
  public:
    explicit Mission(const MissionConfig& cfg);
    ~Mission();
    /// Run to completion. Throws std::runtime_error on a set-up failure.
    MissionResult run();

    // the maps after run() (owned by the mission)
    const cov_grid_t* estimated() const;
    const cov_grid_t* believed() const;
    const cov_grid_t* actual() const;
    const cov_grid_t* desired() const { return desired_; }
    const cov_region_t* region() const;
    /// True path (x, y) samples at 1 Hz and the filtered NAV path at 1 Hz.
    const std::vector<std::pair<double, double>>& true_path() const { return true_path_; }
    const std::vector<std::pair<double, double>>& nav_path() const { return nav_path_; }
    /// Snapshot of the estimated map after each folded track (Fig. 9), with the
    /// true path length at that moment.
    struct Snapshot {
        cov_grid_t* grid;
        size_t true_path_len;
        int track;
    };
    const std::vector<Snapshot>& snapshots() const { return snapshots_; }
    /// The tracks commanded, in order (after run()).
    const std::vector<MissionTrack>& tracks() const { return tracks_; }
    void keep_snapshots(bool on) { keep_snapshots_ = on; }

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    MissionConfig cfg_;
    cov_grid_t* desired_ = nullptr;
    std::vector<std::pair<double, double>> true_path_, nav_path_;
    std::vector<Snapshot> snapshots_;
    std::vector<MissionTrack> tracks_;
    bool keep_snapshots_ = false;
};

}  // namespace cov

#endif  // COV_COVMISSION_MISSION_HPP
