// mission_sequencer.hpp - when the planner decides: the one rule that covplan's
// shell, covmission and covreplay all follow (a pure core: no I/O, no clock,
// no LCM; time only from the messages' utimes).
//
// The rule:
//  - Start: once the caller says the vehicle is ready (on_start(): covplan
//    when a NAV position arrived or its wait for one ran out, covmission and
//    covreplay at the mission's first utime) and a COVERAGE_STATUS has been
//    seen, decide at max(start utime, latest status utime).
//  - After a track: the VEHICLE EVENT_TRACK_FINISHED of the commanded track
//    starts the wait for its smoothed window; the first NAV_TRAJECTORY whose
//    window_end_utime >= the time of that event arms the decision, which is
//    due once a COVERAGE_STATUS reports that window folded (last_window_id >=
//    its window_id), i.e. on the map recomputed with the smoothed window.
//  - No window: if none arrives (every fix refused), the decision is due on
//    the map as it is at the first VEHICLE message more than
//    no_window_timeout_us after the track finished.
//  - A due decision is stamped max(the utime that made it due, the latest
//    status utime): the time of the newest evidence it is made on.
//  - Never on an inexact mirror: while the mirror the planner reads is not
//    exact, next() says kRequestTiles and the decision waits.
//  - Before each decision after a track, the planner's drift model observes the
//    latest smoothed window (window()).
// The MISSION report and the TRACK command of a decision are built by decided().
//
// Reporting follows core_status.hpp: input calls return cov::Input (a refused
// message leaves the state unchanged and is counted), next() returns by value,
// the constructor throws ConfigError on a bad config.
#ifndef COV_COVPLAN_MISSION_SEQUENCER_HPP
#define COV_COVPLAN_MISSION_SEQUENCER_HPP

#include <cstdint>
#include <string>
#include <vector>

#include "cov/common/core_status.hpp"
#include "cov/common/samples.hpp"
#include "plan_core.hpp"

namespace cov {

struct SequencerConfig {
    /// VEHICLE time after a track's end with no smoothed window before the
    /// planner decides on the map as it is, us ([plan] no_window_timeout_s).
    int64_t no_window_timeout_us = 60 * 1000000LL;
};

/** The planner's map as the caller holds it. */
struct MirrorState {
    bool exact = false;        ///< holds the map of the latest status, tile for tile
    int64_t missing_tiles = 0; ///< tiles the latest status lists that it lacks or holds stale
};

enum class SeqAction {
    kWait,         ///< nothing to decide yet
    kDecide,       ///< run the planner now (then decided())
    kRequestTiles, ///< a decision is due but the mirror is not exact: repair it first
    kDone          ///< the mission is over
};

/** What next() says. */
struct SeqStep {
    SeqAction action = SeqAction::kWait;
    int64_t utime = 0;           ///< of the decision (kDecide, kRequestTiles), us
    bool observe_window = false; ///< feed window() to PlanCore::observe_trajectory first
    int64_t missing_tiles = 0;   ///< kRequestTiles: the mirror's count
};

/** A decision as messages: MISSION, and TRACK (track_id -1 when done: cancel). */
struct SeqDecision {
    MissionSample mission;
    TrackCommand track;
};

struct SequencerCounters {
    int64_t vehicle = 0, trajectories = 0, statuses = 0, refused = 0;
    int64_t decisions = 0, timeouts = 0; ///< timeouts: decisions armed with no window
};

class MissionSequencer {
  public:
    /// Throws ConfigError when no_window_timeout_us is not positive.
    MissionSequencer(const SequencerConfig &cfg, const PlanConfig &plan);

    /// The vehicle is ready for its first track at `utime` (repeatable: the
    /// latest utime counts; ignored after the first decision).
    Input on_start(int64_t utime);
    /// Refused: utime before the previous VEHICLE's.
    Input on_vehicle(const VehicleSample &v);
    /// Refused: a window that ends before it starts, a negative window id, or a
    /// utime before the previous NAV_TRAJECTORY's.
    Input on_trajectory(const TrajectoryWindow &w);
    /// Never refused (a status older than the latest leaves the stamp at the
    /// latest; its last_window_id is taken: covmap restarted).
    Input on_status(const CoverageStatusSample &s);

    /// The action now, given the mirror. Cannot fail.
    SeqStep next(const MirrorState &mirror) const;
    /// Record the planner's decision taken for next()'s kDecide at `utime`:
    /// the MISSION report (decision_ms 0: the caller sets the wall-clock time)
    /// and the TRACK command (speed_mps -1: the vehicle's default).
    SeqDecision decided(const PlanDecision &d, int64_t utime);
    /// The MISSION report before any decision (state WAITING).
    MissionSample waiting_report() const;

    /// Smoothed samples of the latest window (what the drift model observes).
    const std::vector<cov_pose_sample_t> &window() const { return window_; }
    bool done() const { return done_; }
    /// A decision is still to be taken: at start, or after the current track.
    bool waiting() const { return start_pending_ || after_track_ || armed_; }
    /// The start decision, or a window-armed one, waits for the map.
    bool awaiting_map() const { return start_pending_ || armed_; }
    /// The start decision is still to be taken.
    bool start_pending() const { return start_pending_; }
    /// A track finished and its window has not come yet.
    bool after_track() const { return after_track_; }
    /// Id of the track commanded last (-1 none).
    int64_t track_id() const { return have_track_ ? track_id_ : -1; }
    int64_t tracks_commanded() const { return next_track_id_; }
    const SequencerCounters &counters() const { return counters_; }
    const SequencerConfig &config() const { return cfg_; }

  private:
    Input refuse(const char *why);
    bool due(int64_t *utime) const;

    SequencerConfig cfg_;
    std::string planner_, stop_rule_;
    double confidence_ = 0.0;
    SequencerCounters counters_;

    int64_t vehicle_utime_ = 0, traj_utime_ = 0;
    bool have_status_ = false;
    int64_t status_utime_ = 0;
    int64_t status_window_ = -1; ///< latest status's last_window_id

    bool start_pending_ = true; ///< the start decision is still to be taken
    bool start_ready_ = false;
    int64_t start_utime_ = 0;
    bool after_track_ = false; ///< a track finished, waiting for its window
    int64_t finished_utime_ = 0;
    bool armed_ = false;        ///< a decision waits for the map
    int64_t armed_window_ = -1; ///< window to see folded (-1: decide on the map as is)
    int64_t armed_utime_ = 0;
    bool done_ = false;
    bool have_track_ = false;
    int64_t track_id_ = -1;
    int64_t next_track_id_ = 0;
    std::vector<cov_pose_sample_t> window_;
};

} // namespace cov

#endif // COV_COVPLAN_MISSION_SEQUENCER_HPP
