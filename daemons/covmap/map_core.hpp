// map_core.hpp - the covmap core: sliding-window probabilistic coverage map.
//
// Functional core (no I/O, no clock, no globals): messages in, state and
// messages out. Time comes only from message utime fields, so the same input
// stream gives the same outputs, byte for byte, live, in covmission and in
// covreplay.
//
// The map is a BASE (looks from smoothed windows, final) plus the PROVISIONAL
// looks of the open window(s), computed from the filtered NAV poses as the
// vehicle moves (Sec. II-E, eq. 15):
//
//   live = base  (+)  provisional legs of windows > last folded
//
// When NAV_TRAJECTORY closes window w, the legs of w are recomputed from the
// smoothed poses and fused into the base (covnav may re-publish the same
// window extended to a later fix of the same surfacing: the fold of w is then
// redone from the base as it was before w, never added twice); the
// provisional looks of w are dropped and live is rebuilt from the new base plus the later windows'
// provisional legs. So the published map never double-counts a pass and never
// keeps a provisional look that the smoother replaced.
//
// A LEG is a time interval of one window during which the sonar was on, the
// vehicle was on a track (VEHICLE mode ON_TRACK) and its heading stayed within
// straight_tol_deg of the leg's axis (turns produce no looks). A leg's looks
// are one pass (libcov pass.h: one look per cell), applied incrementally while
// it grows, which is bit-for-bit the same as applying it at once.
#ifndef COV_COVMAP_MAP_CORE_HPP
#define COV_COVMAP_MAP_CORE_HPP

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cov/common/core_status.hpp"
#include "cov/coverage_resync_t.hpp"
#include "cov/coverage_status_t.hpp"
#include "cov/coverage_tile_t.hpp"
#include "cov/nav_t.hpp"
#include "cov/nav_trajectory_t.hpp"
#include "cov/sonar_t.hpp"
#include "cov/vehicle_t.hpp"
#include "leg_tracker.hpp"
#include "libcov/cov.h"
#include "libcov/handles.hpp"
#include "map_counters.hpp"
#include "map_leg.hpp"
#include "map_publisher.hpp"
#include "map_sink.hpp"
#include "window_folder.hpp"
// the codec and size limit of the messages the core publishes, for the core's
// users that read or build them
#include "cov/wire/tile_codec.hpp"

namespace cov {

struct MapConfig {
    // grid (local frame, metres)
    double origin_x_m = -50.0; ///< grid south-west corner, east
    double origin_y_m = -50.0; ///< grid south-west corner, north
    double width_m = 400.0;    ///< grid extent east
    double height_m = 300.0;   ///< grid extent north
    double cell_m = 0.5;       ///< cell edge
    int bins = COV_K_DEFAULT;  ///< histogram levels per cell
    double origin_lat_deg = 0; ///< lat/lon of the local origin (for map files)
    double origin_lon_deg = 0;
    // workspace polygon (local metres, x0,y0,x1,y1,...) and keep-out holes
    std::vector<double> workspace_xy_m;
    std::vector<std::vector<double>> holes_xy_m;
    // compass heading of the survey legs, deg; NaN: the workspace's long axis
    // (for the planners: see survey_heading_rad() in map_config.hpp; covmap
    // itself maps legs of any heading)
    double survey_heading_deg = std::numeric_limits<double>::quiet_NaN();
    // objective
    cov_objective_t objective{0.9, 0.95, 0.95, 0.985};
    // leg detection
    double straight_tol_deg = 20.0;   ///< max heading deviation from the leg axis
    double max_turn_rate_deg_s = 3.0; ///< a leg starts only below this turn rate
    // publication (message time)
    double publish_period_s = 1.0;
    // input sanity
    double max_time_jump_s = 3600.0; ///< a message further ahead is refused
    double max_position_std_m = 1000.0;
    // cold tiles (docs/cold-tiles.md): a tile not written for cold_after_s of
    // message time is kept zlib-compressed in memory (0: never). Off by
    // default: COVERAGE_STATUS memory_bytes, and so the regression logs and the
    // default mission's log, would change (the maps would not).
    double cold_after_s = 0.0;
    int cold_cache_tiles = 0; ///< inflated cold tiles kept per grid; 0: a grid side + 16
    std::string default_curve = "cobble-10m"; ///< until a SONAR message names one
};

/// Curves the core may use by name: presets are always available; extra ones
/// (the [map.curves] table) are given at creation. The core copies them.
using CurveSet = std::map<std::string, const cov_curve_t *>;

/// The core: a LegTracker (legs from SONAR/VEHICLE/NAV), a WindowFolder (the
/// base and its undo journal) and a MapPublisher (tiles, versions, resync
/// answers, criteria, status) around the live grid. It reports by
/// cov/common/core_status.hpp: create() throws ConfigError, inputs return an
/// Input verdict, outputs go to the caller's MapSink (nullptr: dropped).
class MapCore {
  public:
    /// Build a core; throws ConfigError naming the bad [map] value.
    static std::unique_ptr<MapCore> create(const MapConfig &cfg, const CurveSet &extra_curves);
    ~MapCore();
    MapCore(const MapCore &) = delete;
    MapCore &operator=(const MapCore &) = delete;

    /// Restore the base from a checkpoint (grid geometry and levels must match
    /// the config); refused on mismatch, the core unchanged.
    Input restore(const cov_grid_t *base, int64_t last_window_id, int64_t utime);

    // ---- inputs: a refused message changes nothing but the counters (and
    // the next COVERAGE_STATUS's last_error). A publication is due every
    // publish_period_s of message time and after each fold.
    Input on_nav(const nav_t &m, MapSink *sink);
    Input on_sonar(const sonar_t &m);
    Input on_vehicle(const vehicle_t &m);
    Input on_trajectory(const nav_trajectory_t &m, MapSink *sink);
    /// A subscriber lost tiles: the next publication carries the whole map.
    void request_resync() { publisher_.request_full(); }
    /// A mirror's per-tile repair request (COVERAGE_RESYNC, coverage_resync_t):
    /// the next publication also carries every named tile at its current
    /// version (a named tile that is all ones now, not in the table, is not
    /// sent: the next table tells the mirror). A full request, or one of
    /// another epoch (the mirror has not seen this process yet) or of another
    /// tile grid, is answered with the whole map. Returns the number of tiles
    /// queued, or -1 for a full answer. The shells answer at once
    /// (publish_now()).
    int on_resync(const coverage_resync_t &r) { return publisher_.on_resync(r); }
    /// Publish now at the latest message time (e.g. at shutdown, on resync).
    void publish_now(MapSink *sink);

    /// The live map, with every NAV accepted so far applied (sync_live()).
    const cov_grid_t *live() {
        sync_live();
        return live_.get();
    }
    /// Map session of this core (coverage_tile_t.epoch): the utime of its first
    /// publication (at least 1); 0 before it.
    int64_t epoch() const { return publisher_.epoch(); }
    /// Version of a tile as published: the publication at which its content
    /// last changed; 0 when it is all ones and not in the table.
    int64_t tile_version(int32_t tx, int32_t ty) const { return publisher_.tile_version(tx, ty); }
    int64_t publication() const { return publisher_.publication(); }
    const cov_grid_t *base() const { return folder_.base(); }
    /// heap bytes of the undo journal of the last fold
    size_t undo_bytes() const { return folder_.undo_bytes(); }
    /// heap bytes of the grids and the undo journal, a tile the grids share
    /// counted once (COVERAGE_STATUS memory_bytes)
    size_t memory_bytes();
    int64_t last_window_id() const { return folder_.last_window(); }
    int64_t last_utime() const { return last_utime_; }
    const MapCounters &counters() const { return counters_; }
    MapCounters &counters() { return counters_; }
    const cov_region_t *region() const { return region_.get(); }
    const cov_objective_t &objective() const { return cfg_.objective; }
    const MapConfig &config() const { return cfg_; }
    /// Criteria of the live map now.
    cov_criteria_t criteria();
    size_t provisional_legs() const { return tracker_.legs().size(); }
    /// Tests and fuzzing: recompute from scratch what the core keeps
    /// incrementally and compare (O(map), never called by the daemons):
    /// live == base + the open windows' legs applied at once; the undo journal
    /// holds only the last fold's tiles; the cached criteria == a full evaluation
    /// of live, bit for bit; a tile unwritten since the last publication equals
    /// the published copy. false and *why on the first difference. (That a
    /// loss-free mirror equals live after every publication is checked by the
    /// tests and the fuzz target with a real TileMirror.)
    bool self_check(std::string *why);

  private:
    struct Parts; // what create() builds and checks
    MapCore(const MapConfig &cfg, Parts &&parts);
    Input reject(int64_t *counter, const char *reason, const std::string &detail = "");
    bool time_ok(int64_t utime) const;
    void apply_live(Leg &leg, bool all);
    void sync_live();
    void fold_window(const std::vector<cov_pose_sample_t> &tr, int64_t window_id, bool redo,
                     MapSink &sink);
    void apply_pending_redo(MapSink &sink);
    void rebuild_live(bool all);
    void share_from_base(const std::vector<size_t> &slots);
    void publish(int64_t utime, MapSink &sink);
    void cool(int64_t utime);

    MapConfig cfg_;
    MapCounters counters_;
    LookModels models_;
    WorkspacePtr workspace_;
    RegionPtr region_;
    GridPtr live_;
    LegTracker tracker_;
    WindowFolder folder_;
    MapPublisher publisher_;
    uint64_t live_sync_gen_ = 0;  ///< live_'s generation when it last equalled base + legs
    bool live_pending_ = false;   ///< a leg grew since sync_live() last applied the growth
    int64_t last_utime_ = 0;      ///< latest accepted message time
    int64_t last_cool_utime_ = 0; ///< message time of the latest cov_grid_cool
    /// an open leg's headings stay within straight_tol_deg <= 75 deg of its
    /// axis, so the pass's band never hits its 0.25 cosine floor and a suffix
    /// of the leg gives the whole leg's looks (apply_leg)
    bool suffix_exact_ = false;
};

} // namespace cov

#endif // COV_COVMAP_MAP_CORE_HPP
