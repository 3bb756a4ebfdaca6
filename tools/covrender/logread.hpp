// logread.hpp — cov_render_log: what covrender takes from an LCM event log.
//
// Reads a standard LCM event log (lcm_eventlog) once, in event order:
//   COVERAGE_TILE   coverage_tile_t: applied to a mirror grid (an exact copy
//                   of covmap's map when no tile is lost). A message with a new
//                   geometry (origin, cell, size, levels) starts a new mirror.
//   TRACK           track_t: planned tracks (a repeated track_id replaces the
//                   earlier one; id -1 "stop" is ignored).
//   NAV             nav_t: the estimated path (x_m, y_m).
//   TRUTH           truth_t: the true path (simulator only).
//   VEHICLE         vehicle_t: EVENT_TRACK_FINISHED marks the end of a track.
//   NAV_TRAJECTORY  nav_trajectory_t: a smoothed window. One snapshot per
//                   window: covnav re-publishes the same window_id, extended,
//                   at each fix of one surfacing (about 1 Hz), and consecutive
//                   publications of one window_id update that window's
//                   snapshot instead of adding one (a 25-track mission has
//                   about 1200 publications and 26 windows). When the log has
//                   VEHICLE messages only the windows that end a track are
//                   kept, by covmission's and covplan's rule: after a track
//                   finished, the first publication whose window_end_utime
//                   reaches the finish time (the surfacing before the first
//                   track is a window but no track end); its track is the
//                   TRACK of the finished track_id. Without VEHICLE every
//                   window is kept, with the latest TRACK received before the
//                   window's first publication (the planner may send the next
//                   one during the surfacing).
//                   The snapshot is taken of the mirror once covmap has folded
//                   the window's latest version: at the first complete
//                   COVERAGE_TILE publication whose utime is >= that version's
//                   utime; failing that, just before the next window or at the
//                   end of the log. It carries the true and estimated paths up
//                   to the latest version's utime.
// Any other channel is ignored. A message that does not decode (including a
// negative array length, which the generated code reports by throwing) or
// fails validation (non-finite values, bad sizes) is skipped and counted.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "libcov/handles.hpp"
#include "render.hpp"

#include "libcov/handles.hpp"

namespace cov::render {

using cov::GridPtr; // covrender's shell names it through this namespace

struct LogChannels {
    std::string tile = "COVERAGE_TILE";
    std::string track = "TRACK";
    std::string nav = "NAV";
    std::string truth = "TRUTH";
    std::string trajectory = "NAV_TRAJECTORY";
    std::string vehicle = "VEHICLE";
};

struct TrackSnapshot {
    std::int64_t window_id = -1;
    std::int64_t utime = 0;     // utime of the window's latest NAV_TRAJECTORY (us)
    std::int64_t map_utime = 0; // utime of the map state snapshotted (us)
    bool has_track = false;
    bool ends_track = false; // matched a VEHICLE track-finished event
    TrackSeg track;          // the track just followed (if has_track)
    PolylineM truth;         // true path up to utime
    PolylineM estimated;     // estimated path up to utime
    GridPtr grid;            // the mirror at that moment (null if no tile yet)
};

struct LogCounters {
    std::int64_t events = 0; // events read
    std::int64_t tiles_applied = 0;
    std::int64_t tiles_rejected = 0;  // decoded but inconsistent (size, index, levels)
    std::int64_t tile_seq_gaps = 0;   // tiles missing according to seq
    std::int64_t mirror_resets = 0;   // geometry changes (a new mirror started)
    std::int64_t decode_failures = 0; // messages on our channels that did not decode
    std::int64_t invalid = 0;         // decoded but non-finite / out of range, skipped
    std::int64_t trajectories = 0;    // NAV_TRAJECTORY publications decoded (all versions)
    std::int64_t vehicle_events = 0;  // VEHICLE messages decoded
    std::int64_t tracks_finished = 0; // of which EVENT_TRACK_FINISHED
};

struct LogData {
    GridPtr mirror; // the map at the end of the log (null if no tile)
    std::int64_t mirror_utime = 0;
    std::vector<TrackSeg> tracks; // planned tracks, in order of first appearance
    PolylineM estimated;          // NAV
    std::vector<std::int64_t> estimated_utime;
    PolylineM truth; // TRUTH
    std::vector<std::int64_t> truth_utime;
    std::vector<TrackSnapshot> snapshots; // one per track end (see NAV_TRAJECTORY above)
    LogCounters counters;
};

// Read a log. Returns false with *err set if the file cannot be opened (a
// truncated last event ends the read normally). *out is replaced.
bool read_log(const std::string &path, const LogChannels &ch, LogData *out, std::string *err);

} // namespace cov::render
