// plan_shell.hpp - the covplan LCM shell: keeps an exact mirror of covmap's map
// from COVERAGE_TILE, follows the vehicle (NAV, VEHICLE) and the navigation
// windows (NAV_TRAJECTORY), asks PlanCore for the next track at the same
// points as covmission does, and publishes TRACK and MISSION. Used by the
// covplan daemon and by the tests over memq://.
//
// When it decides: MissionSequencer's rule (mission_sequencer.hpp), the same
// as covmission's and covreplay's. The shell reports the vehicle ready for its
// first track (MissionSequencer::on_start) once a NAV message with a position
// has arrived, or options.initial_nav_wait_us of tick() time has passed (the
// vehicle is then assumed at the origin), and calls the planner whenever the
// sequencer says kDecide on a mirror that agrees with the latest
// COVERAGE_STATUS (check_status).
// It never decides on a mirror that is not exact: a lost, refused or stale tile
// (against the COVERAGE_STATUS tile table) publishes a request on
// COVERAGE_RESYNC (a cov::coverage_resync_t naming the tiles, or the whole map
// before any table; repeated every resync_retry_us of tick() time while
// unanswered) and the decision waits for the answer.
//
// UDP may lose a TRACK: the current track is re-sent at every heartbeat until
// a VEHICLE message shows it started. MISSION is re-sent at 1 Hz (heartbeat)
// with the state of the moment (WAITING while a decision waits for the map).
// When PlanCore says done: MISSION done=true (state DONE) and a TRACK with
// track_id -1 (cancel any pending track, covsim's convention).
//
// Handlers decode, validate (finite, time not going backwards), update and
// return; a bad message is dropped, counted and logged at a limited rate.
#ifndef COV_COVPLAN_PLAN_SHELL_HPP
#define COV_COVPLAN_PLAN_SHELL_HPP

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "cov/mission_t.hpp"
#include "cov/track_t.hpp"
#include "cov/wire/mirror.hpp"
#include "mission_sequencer.hpp"
#include "plan_core.hpp"

namespace cov {

struct PlanChannels {
    std::string tile = "COVERAGE_TILE";
    std::string status = "COVERAGE_STATUS";
    std::string resync = "COVERAGE_RESYNC"; ///< output: request a full batch from covmap
    std::string nav = "NAV";
    std::string trajectory = "NAV_TRAJECTORY";
    std::string vehicle = "VEHICLE";
    std::string track = "TRACK";
    std::string mission = "MISSION";
};

struct PlanShellOptions {
    int64_t initial_nav_wait_us = 5000000; ///< tick() time to wait for a NAV position at start
    int64_t resync_retry_us = 2000000;     ///< tick() time between resync requests
    int64_t heartbeat_us = 1000000;        ///< tick() time between MISSION heartbeats
    double speed_mps = 0.0;                ///< TRACK speed (<= 0: the vehicle's default)
    bool log_decisions = false;            ///< one line per decision on stderr
    SequencerConfig sequencer;             ///< when to decide ([plan] no_window_timeout_s)
    /// the mirror's cold tiles ([map] cold_after_s, cold_cache_tiles; 0: off)
    double mirror_cold_after_s = 0.0;
    int mirror_cold_cache_tiles = 0;
};

struct PlanShellCounters {
    int64_t tiles = 0, tile_gaps = 0, tiles_invalid = 0;
    int64_t statuses = 0, status_mismatches = 0;
    int64_t resync_requests = 0, resyncs_completed = 0;
    int64_t nav = 0, vehicle = 0, trajectories = 0;
    int64_t rejected = 0, decode_failures = 0;
    int64_t decisions = 0, track_resends = 0;
    int64_t heartbeats = 0;
};

class PlanShell {
  public:
    /// lcm must outlive the shell; subscribes in the constructor.
    PlanShell(lcm::LCM *lcm, std::unique_ptr<PlanCore> core, PlanChannels ch,
              PlanShellOptions opt = PlanShellOptions());
    ~PlanShell();
    PlanShell(const PlanShell &) = delete;
    PlanShell &operator=(const PlanShell &) = delete;

    /// Periodic work (now_us: CLOCK_MONOTONIC, or any steady clock in tests):
    /// resync retries, the initial NAV wait, TRACK re-sends, MISSION heartbeat.
    void tick(int64_t now_us);

    bool done() const { return seq_.done(); }
    /// The decision currently waits for the map (after a track, or at start).
    bool awaiting() const { return seq_.awaiting_map(); }
    const TileMirror &mirror() const { return mirror_; }
    const PlanShellCounters &counters() const { return counters_; }
    PlanCore &core() { return *core_; }
    /// Every decision taken, in order, with the MISSION message sent for it.
    const std::vector<PlanDecision> &decisions() const { return decisions_; }
    const mission_t &last_mission() const { return mission_; }

  private:
    void on_tile(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_status(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_nav(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_vehicle(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_trajectory(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void bad_message(const std::string &ch, const char *type);
    void reject(const std::string &ch, const char *why);
    /// Ask covmap for the tiles the mirror lacks (all of them before a tile
    /// table is known); force: even while a request is outstanding.
    void request_resync(bool force = false);
    void refused(const std::string &ch, const Input &in);
    void try_decide();
    void decide(const SeqStep &step);
    void publish_mission(int8_t state);

    lcm::LCM *lcm_;
    std::unique_ptr<PlanCore> core_;
    PlanChannels ch_;
    PlanShellOptions opt_;
    std::vector<lcm::Subscription *> subs_;
    TileMirror mirror_;
    PlanShellCounters counters_;

    // map state
    bool status_ok_ = false; ///< the latest COVERAGE_STATUS agreed with the mirror
    int64_t status_utime_ = 0;
    bool resync_outstanding_ = false;
    int64_t resync_sent_us_ = -1; ///< tick time of the last request (-1: send at next tick)
    // vehicle state
    bool have_nav_ = false;
    double nav_x_ = 0, nav_y_ = 0;
    int64_t nav_utime_ = 0, vehicle_utime_ = 0;
    int64_t vehicle_track_ = -1; ///< latest VEHICLE track_id
    // decision state
    MissionSequencer seq_;
    bool initial_wait_over_ = false;
    int64_t first_tick_us_ = -1;
    bool have_track_ = false;
    track_t track_;     ///< the latest TRACK sent
    mission_t mission_; ///< the latest MISSION sent
    int64_t last_heartbeat_us_ = -1;
    std::vector<PlanDecision> decisions_;
};

} // namespace cov

#endif // COV_COVPLAN_PLAN_SHELL_HPP
