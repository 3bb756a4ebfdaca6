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
// redone from the base as it was before w, never added twice); the provisional looks of w are
// dropped and live is rebuilt from the new base plus the later windows'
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
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cov/coverage_resync_t.hpp"
#include "cov/coverage_status_t.hpp"
#include "cov/coverage_tile_t.hpp"
#include "cov/nav_t.hpp"
#include "cov/nav_trajectory_t.hpp"
#include "cov/sonar_t.hpp"
#include "cov/vehicle_t.hpp"
#include "libcov/cov.h"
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
    std::string default_curve = "cobble-10m"; ///< until a SONAR message names one
};

/// Curves the core may use by name: presets are always available; extra ones
/// (the [map.curves] table) are given at creation. The core copies them.
using CurveSet = std::map<std::string, const cov_curve_t *>;

struct MapCounters {
    int64_t nav_accepted = 0, nav_rejected = 0;
    int64_t trajectory_accepted = 0, trajectory_rejected = 0;
    int64_t sonar_accepted = 0, sonar_rejected = 0;
    int64_t vehicle_accepted = 0, vehicle_rejected = 0;
    int64_t checkpoints_written = 0, checkpoint_failures = 0;
    int64_t resync_requests = 0; ///< on_resync() calls
    int64_t resync_full = 0;     ///< of those, answered with the whole map
    int64_t tiles_requested = 0; ///< tiles named by per-tile requests (valid, distinct)
    int64_t tiles_resent = 0;    ///< unchanged tiles re-sent because a request named them
    int64_t tiles_unchanged = 0; ///< written tiles not sent: their bytes equal the published ones
    int64_t redo_deferred = 0;   ///< re-published windows held for the next publication
};

class MapCore {
  public:
    /// Build a core; on failure returns nullptr and *err names the problem.
    static std::unique_ptr<MapCore> create(const MapConfig &cfg, const CurveSet &extra_curves,
                                           std::string *err);
    ~MapCore();
    MapCore(const MapCore &) = delete;
    MapCore &operator=(const MapCore &) = delete;

    /// Restore the base from a checkpoint (grid geometry must match the
    /// config). Returns false and *err on mismatch; the core is unchanged.
    bool restore(const cov_grid_t *base, int64_t last_window_id, int64_t utime, std::string *err);

    // ---- inputs: each returns true if accepted; a rejected message changes
    // nothing but the counters and last_error().
    bool on_nav(const nav_t &m);
    bool on_sonar(const sonar_t &m);
    bool on_vehicle(const vehicle_t &m);
    bool on_trajectory(const nav_trajectory_t &m);
    /// A subscriber lost tiles: the next publication carries the whole map.
    void request_resync() { resync_ = true; }
    /// A mirror's per-tile repair request (COVERAGE_RESYNC, coverage_resync_t):
    /// the next publication also carries every named tile at its current
    /// version (a named tile that is all ones now, not in the table, is not
    /// sent: the next table tells the mirror). A full request, or one of
    /// another epoch (the mirror has not seen this process yet) or of another
    /// tile grid, is answered with the whole map. Returns the number of tiles
    /// queued, or -1 for a full answer. The shells answer at once
    /// (publish_now(), then take_output()).
    int on_resync(const coverage_resync_t &r);

    // ---- outputs
    struct Output {
        std::vector<coverage_tile_t> tiles; ///< one publication (may be empty)
        bool has_status = false;
        coverage_status_t status;
        bool checkpoint_due = false; ///< base changed: write it now
    };
    /// Everything produced since the last call (publication is due every
    /// publish_period_s of message time, after each fold, and on resync).
    Output take_output();
    /// Force a publication at the latest message time (e.g. at shutdown).
    void publish_now();

    const cov_grid_t *live() const { return live_; }
    /// Map session of this core (coverage_tile_t.epoch): the utime of its first
    /// publication (at least 1); 0 before it.
    int64_t epoch() const { return epoch_; }
    /// Version of a tile as published: the publication at which its content
    /// last changed; 0 when it is all ones and not in the table.
    int64_t tile_version(int32_t tx, int32_t ty) const;
    int64_t publication() const { return publication_; }
    const cov_grid_t *base() const { return base_; }
    /// heap bytes of the two grids and the undo journal, a tile live shares
    /// with base counted once (COVERAGE_STATUS memory_bytes)
    size_t memory_bytes() const;
    int64_t last_window_id() const { return last_window_; }
    int64_t last_utime() const { return last_utime_; }
    const MapCounters &counters() const { return counters_; }
    MapCounters &counters() { return counters_; }
    const std::string &last_error() const { return last_error_; }
    const cov_region_t *region() const { return region_; }
    const cov_objective_t &objective() const { return cfg_.objective; }
    const MapConfig &config() const { return cfg_; }
    /// Criteria of the live map now.
    cov_criteria_t criteria() const;
    size_t provisional_legs() const { return legs_.size(); }
    /// Tests and fuzzing: recompute from scratch what the core keeps
    /// incrementally and compare (O(map), never called by the daemons):
    /// live == base + the open windows' legs applied at once; the undo journal
    /// holds only the last fold's tiles; the cached criteria == a full evaluation
    /// of live, bit for bit; a tile unwritten since the last publication equals
    /// the published copy publish() compares with. false and *why on the first
    /// difference. (That a loss-free mirror equals live after every publication
    /// is checked by the tests and the fuzz target with a real TileMirror.)
    bool self_check(std::string *why);

  private:
    struct Leg {
        int64_t window_id = 0;
        std::string curve;
        std::vector<cov_pose_sample_t> samples; ///< filtered poses
        cov_pass_axis_t axis{};
        double axis_heading_rad = 0;
        double a_done_m = 0; ///< applied up to (exclusive)
        bool open = true;
        // Incremental application (apply_leg, all == false) of an open leg:
        // the "records", samples whose along-track coordinate exceeds every
        // earlier sample's (the samples cov_pass_traverse keeps), found once
        // each, so that a NAV costs O(new samples), not O(leg).
        std::vector<size_t> recs; ///< indices of the records, in order
        size_t rec_scanned = 0;   ///< samples [0, rec_scanned) examined
        size_t rec_from = 0;      ///< recs[rec_from]: the last record at or before a_done_m
        double rec_max_m = 0;     ///< along-track coordinate of the last record
    };
    explicit MapCore(const MapConfig &cfg);
    bool time_ok(int64_t utime, const char *what);
    bool reject(int64_t *counter, const std::string &why);
    const cov_lookmodel_t *lookmodel(const std::string &curve);
    void close_leg();
    void extend_leg(Leg &leg, const cov_pose_sample_t &s);
    bool apply_leg(cov_grid_t *g, Leg &leg, bool all);
    void fold_leg(const Leg &leg, const std::vector<cov_pose_sample_t> &tr, int64_t window);
    void fold_window(const std::vector<cov_pose_sample_t> &tr, int64_t window_id, bool redo);
    void apply_pending_redo();
    static void journal_hook(void *ctx, int32_t tx, int32_t ty, const cov_q16_t *old);
    void clear_undo();
    size_t undo_bytes() const;
    void rebuild_live(bool all);
    std::vector<size_t> tiles_written_since(const cov_grid_t *g, uint64_t generation,
                                            const cov_grid_t *other) const;
    void share_tiles(cov_grid_t *dst, const cov_grid_t *src, const std::vector<size_t> &slots);
    void publish(int64_t utime);
    /// live's tile differs in bytes from the copy last published (pub_)
    bool differs_from_published(int32_t tx, int32_t ty) const;

    MapConfig cfg_;
    cov_levels_t levels_{};
    cov_grid_t *base_ = nullptr;
    cov_grid_t *live_ = nullptr;
    std::vector<Leg> last_legs_;     ///< filtered legs of the last folded window
    std::vector<size_t> fold_tiles_; ///< tiles the last fold (and its redo restore) wrote, sorted
    /// undo journal of the last fold: (tile slot, its content before; empty =
    /// it was unallocated), the first content of each tile the fold changed
    std::vector<std::pair<size_t, std::vector<cov_q16_t>>> undo_;
    std::vector<uint8_t> undo_mark_; ///< per tile: in undo_
    std::vector<cov_pose_sample_t>
        pending_redo_; ///< latest re-publication of the last window, not yet folded
    bool has_pending_redo_ = false;
    uint64_t live_sync_gen_ = 0;  ///< live_'s generation when it last equalled base_ + legs
    uint64_t live_pub_gen_ = 0;   ///< live_'s generation at the last publication
    cov_grid_t *pub_ = nullptr;   ///< the tiles as last published (sharing live's memory)
    std::vector<cov_q16_t> ones_; ///< one tile of "nothing seen"
    cov_workspace_t *workspace_ = nullptr;
    cov_region_t *region_ = nullptr;
    std::map<std::string, cov_curve_t *> curves_;
    std::map<std::string, cov_lookmodel_t *> models_;

    // inputs state. SONAR and VEHICLE changes are kept by their utime and
    // looked up at each NAV's utime, so the result does not depend on the
    // order in which the channels arrive (live over UDP vs replayed log).
    struct SonarState {
        int64_t utime;
        bool on;
        std::string curve;
    };
    struct ModeState {
        int64_t utime;
        int8_t mode;
    };
    std::vector<SonarState> sonar_hist_;
    std::vector<ModeState> mode_hist_;
    const SonarState *sonar_at(int64_t utime) const;
    int8_t mode_at(int64_t utime) const;
    void prune_history(int64_t utime);
    std::string curve_; ///< curve of the latest SONAR (for new legs' defaults)
    bool have_prev_nav_ = false;
    cov_pose_sample_t prev_nav_{};
    std::vector<Leg> legs_; ///< provisional legs of windows > last folded, time order
    int64_t last_window_ = -1;
    int64_t windows_folded_ = 0;
    int64_t last_utime_ = 0; ///< latest accepted message time

    // outputs state
    int64_t next_publish_utime_ = 0;
    int64_t publication_ = 0;
    int64_t tile_seq_ = 0;
    int64_t epoch_ = 0;
    std::vector<int64_t> version_;   ///< per tile (ty * tiles_x + tx), as published
    std::vector<uint8_t> requested_; ///< named by a repair request since the last publication
    bool any_requested_ = false;
    bool live_changed_ = true; ///< live_ written since the last publication
    /// an open leg's headings stay within straight_tol_deg <= 75 deg of its
    /// axis, so the pass's band never hits its 0.25 cosine floor and a suffix
    /// of the leg gives the whole leg's looks (apply_leg)
    bool suffix_exact_ = false;
    bool have_criteria_ = false;
    cov_criteria_t criteria_{};              ///< of live_ at the last publication
    std::vector<cov_criteria_part_t> parts_; ///< per tile, of live_ at parts_stamp_
    std::vector<uint64_t> parts_stamp_;      ///< live_'s tile stamp when its part was computed
    bool resync_ = true;                     ///< the first publication is a full one
    bool publish_pending_ = false;
    Output out_;
    MapCounters counters_;
    std::string last_error_;
};

} // namespace cov

#endif // COV_COVMAP_MAP_CORE_HPP
