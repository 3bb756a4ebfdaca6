// replay.hpp - cov_replay: deterministic replay of an LCM log through the
// navigation, map and planner cores, wired exactly as covmission wires them
// (tools/covmission/mission.cpp), on the log's own time.
//
// Inputs (fed to the cores in log order):
//   HEADING  -> NavCore::add_heading
//   DVL      -> NavCore::add_dvl      (may emit NAV)
//   GPS      -> NavCore::add_gps      (may emit NAV_TRAJECTORY)
//   VEHICLE  -> NavCore::add_vehicle, MapCore::on_vehicle; EVENT_TRACK_FINISHED
//               arms the planner
//   SONAR    -> MapCore::on_sonar
//   TRACK    -> open-loop mode only: copied to the output (the planner is off)
// Derived (computed, written to the output log, compared with the log's own):
//   NAV             each NavCore estimate -> MapCore::on_nav, then the map's output
//   NAV_TRAJECTORY  each smoothed window  -> MapCore::on_trajectory, then the
//                   map's output, then (closed loop) a planner decision if the
//                   window reaches the last EVENT_TRACK_FINISHED
//   COVERAGE_TILE, COVERAGE_STATUS   MapCore's publications (applied to a
//                   TileMirror, the planner's map, as covmission does)
//   MISSION, TRACK  closed loop: PlanCore decisions (decision_ms = 0)
// As in covmission: at the start (the utime of the log's first message of one
// of our types) the map core gets a VEHICLE "surfaced" and publishes a full
// map, and the planner makes its first decision; at the end the map publishes
// once more. When to decide is MissionSequencer's rule (covplan's and
// covmission's), re-derived from the replayed messages: the logged MISSION is
// only compared with the replayed one (--check), never read back.
//
// Core state depends only on the messages, never on the wall clock, so the
// outputs are byte-identical run after run.
#ifndef COV_COVREPLAY_REPLAY_HPP
#define COV_COVREPLAY_REPLAY_HPP

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "covnav/nav_core.hpp"
#include "covnav/nav_report.hpp"
#include "lcmlog.hpp"
#include "map_core.hpp"
#include "mission_sequencer.hpp"
#include "plan_core.hpp"

namespace cov::replay {

/** Channel names (overridable with --channel ROLE=NAME). */
struct Channels {
    std::string depth = "DEPTH";
    std::string dvl = "DVL", heading = "HEADING", gps = "GPS", vehicle = "VEHICLE", sonar = "SONAR",
                track = "TRACK", nav = "NAV", trajectory = "NAV_TRAJECTORY", tile = "COVERAGE_TILE",
                status = "COVERAGE_STATUS", mission = "MISSION";
    /** Rename the channel of `role` (its default name, e.g. "DVL"); false if no such role. */
    bool set(const std::string &role, const std::string &name);
    static const char *roles() {
        return "DVL HEADING GPS VEHICLE SONAR TRACK NAV NAV_TRAJECTORY "
               "COVERAGE_TILE COVERAGE_STATUS MISSION";
    }
};

struct ReplayConfig {
    nav::NavParams nav;
    GeoOrigin origin;
    MapConfig map;
    CurveSet curves; ///< extra curves ([map.curves]); not owned
    PlanConfig plan;
    SequencerConfig sequencer; ///< when the planner decides ([plan] no_window_timeout_s)
    double start_x_m = 0,
           start_y_m = 0;   ///< vehicle position for a decision before nav is initialised
    bool open_loop = false; ///< TRACK is an input; no planner
    Channels ch;
};

/** What a quick pass over the log finds (before the replay). */
struct LogScan {
    int64_t events = 0;
    int64_t input_events = 0;              ///< on the input channels (any payload)
    std::map<std::string, int64_t> counts; ///< events per channel
    bool have_start = false;
    int64_t start_utime = 0;                ///< utime of the first message of one of our types
    std::string planner, stop_rule, seabed; ///< from the first MISSION / SONAR ("" if none)
};
LogScan scan_log(LogReader &r, const Channels &ch);

/** One channel in the log. */
struct ChannelStats {
    std::string role; ///< "input", "derived", "ignored" or "unknown"
    std::string type; ///< cov.X_t of the first message's fingerprint, "" if not ours
    int64_t events = 0;
    int64_t decode_failures = 0;
    int64_t bytes = 0;
    int64_t first_timestamp = 0, last_timestamp = 0; ///< event timestamps, us
};

struct DecodeFailure {
    uint64_t offset = 0; ///< of the event
    std::string channel;
    std::string why;
};

/** Replayed vs logged messages of one derived channel. */
struct ChannelCheck {
    bool present = false; ///< the log has this channel (else not compared)
    int64_t replayed = 0, logged = 0, compared = 0, identical = 0, differing = 0;
    int64_t not_compared = 0; ///< logged messages that do not decode
};

struct FirstDifference {
    bool any = false;
    std::string channel;
    int64_t index = 0;   ///< message number on the channel (0-based)
    int64_t utime = 0;   ///< of the logged message
    uint64_t offset = 0; ///< of the logged event
    std::string field;   ///< what differs
};

struct ReplayResult {
    std::string input;
    uint64_t input_bytes = 0;
    int64_t events = 0;
    std::map<std::string, ChannelStats> channels;
    int64_t input_events = 0, derived_logged_events = 0, ignored_events = 0, unknown_events = 0;
    std::vector<DecodeFailure> decode_failures; ///< the first kMaxKept
    int64_t decode_failure_count = 0;
    std::vector<LogProblem> problems;
    int64_t garbage_regions = 0, garbage_bytes = 0;
    bool truncated = false;
    std::map<std::string, int64_t> outputs; ///< derived messages written per channel
    int64_t output_events = 0;
    int64_t start_utime = 0, end_utime = 0;
    double log_span_s = 0, wall_time_s = 0, realtime_factor = 0;
    std::string planner, stop_rule, seabed;
    bool open_loop = false;
    int decisions = 0, tracks = 0;
    bool mission_done = false;
    std::string end_reason;
    cov_criteria_t criteria{};
    double confident_mean = 0;
    uint32_t map_crc = 0;
    MapCounters map_counters;
    nav::NavCounters nav_counters;
    nav::NavReport nav_report; ///< every fix: innovation, predicted covariance, NIS, outcome
    std::vector<std::pair<double, double>> nav_path; ///< NAV (x, y) at 1 Hz, m
    std::map<std::string, ChannelCheck> checks;
    FirstDifference first_difference;
    bool identical = true; ///< every present derived channel matched
    static constexpr size_t kMaxKept = 1000;
};

using Progress = std::function<void(uint64_t offset, uint64_t size)>;

class Replayer {
  public:
    /** nullptr and *err on a bad configuration. `cfg.curves` must outlive the replayer. */
    static std::unique_ptr<Replayer> create(const ReplayConfig &cfg, std::string *err);
    ~Replayer();
    Replayer(const Replayer &) = delete;
    Replayer &operator=(const Replayer &) = delete;

    /**
     * Replay the whole log (from its start). Derived messages go to `out` (may
     * be nullptr). Returns false and *err when the log holds none of the input
     * channels (nothing is replayed then). `progress` (may be empty) is called
     * now and then with the byte offset reached.
     */
    bool run(LogReader &log, const LogScan &scan, LogWriter *out, ReplayResult *res,
             std::string *err, const Progress &progress = {});

    /** The live map after run(). */
    const cov_grid_t *map() const;

  private:
    Replayer();
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/** cov_mapfile_save of `g` with the meta covmission writes. false and *err on failure. */
bool save_map(const std::string &path, const cov_grid_t *g, const GeoOrigin &origin,
              std::string *err);

/** summary.json text (deterministic except wall_time_s and realtime_factor). */
std::string summary_json(const ReplayResult &r);
/**
 * The deterministic numbers of a replay as "key value" lines (the regression
 * goldens of test/data): counts, problems, criteria, map CRC, check result.
 */
std::string golden_text(const ReplayResult &r);

} // namespace cov::replay

#endif // COV_COVREPLAY_REPLAY_HPP
