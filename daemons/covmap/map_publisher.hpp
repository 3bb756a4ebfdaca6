// map_publisher.hpp - MapCore's publications: which tiles to send, their
// versions, the repair (resync) answers, the incremental criteria and the
// COVERAGE_STATUS.
//
// A tile the subscribers hold can differ from live only if live wrote it since
// the last publication, and then only if its bytes differ from the published
// ones (a copy that shares live's tile memory, so it costs only the tiles live
// wrote since): those are sent with a new version, the publication's number.
// A full publication sends every allocated tile; a repair request adds the
// named tiles that are in the table. The criteria are kept per tile and
// recomputed only for the tiles written since.
//
// The publisher reads live and base only through the grid API (tile pointers,
// stamps, sharing), so that a tile cache can sit behind the grids.
#ifndef COV_COVMAP_MAP_PUBLISHER_HPP
#define COV_COVMAP_MAP_PUBLISHER_HPP

#include <cstdint>
#include <string>
#include <vector>

#include "cov/coverage_resync_t.hpp"
#include "libcov/cov.h"
#include "libcov/handles.hpp"
#include "map_counters.hpp"
#include "map_sink.hpp"

namespace cov {

/// What the status reports of the rest of the core at a publication.
struct MapState {
    const cov_grid_t *base = nullptr;
    size_t undo_bytes = 0;
    int64_t windows_folded = 0;
    int64_t last_window_id = -1;
    int64_t provisional_legs = 0;
};

class MapPublisher {
  public:
    /// published: an empty grid of live's geometry; region and counters must
    /// outlive the publisher
    MapPublisher(GridPtr published, const cov_region_t *region, const cov_objective_t &objective,
                 double publish_period_s, MapCounters &counters);
    MapPublisher(const MapPublisher &) = delete;
    MapPublisher &operator=(const MapPublisher &) = delete;

    /// a periodic publication is due at utime
    bool due(int64_t utime) const { return utime >= next_publish_utime_; }
    /// the next publication carries the whole map
    void request_full() { full_ = true; }
    /// A mirror's per-tile repair request: the named tiles that are in the
    /// table go out with the next publication. A full request, or one of
    /// another epoch or tile grid, asks for the whole map. Returns the number
    /// of tiles queued, or -1 for a full answer.
    int on_resync(const coverage_resync_t &r);
    /// live was written (its criteria need a look at the next publication)
    void live_written() { live_changed_ = true; }
    /// the COVERAGE_STATUS last_error text from now on
    void note_error(std::string why) { status_error_ = std::move(why); }
    /// Publish live at utime to sink: its tiles, then the status.
    void publish(const cov_grid_t *live, const MapState &st, int64_t utime, MapSink &sink);

    int64_t epoch() const { return epoch_; }
    int64_t publication() const { return publication_; }
    int64_t tile_version(int32_t tx, int32_t ty) const;
    const cov_grid_t *published() const { return pub_.get(); }
    /// Compress the published copy's cold tiles (cov_grid_cool); false on ENOMEM.
    bool cool(int64_t utime) { return cov_grid_cool(pub_.get(), utime, nullptr) == COV_OK; }
    /// Tests: the cached criteria equal `full` (a full evaluation of live) and
    /// every tile unwritten since the last publication is the published one.
    bool check(const cov_grid_t *live, const cov_criteria_t &full, std::string *why) const;

  private:
    struct Send {
        int32_t tx, ty;
        bool changed;
    };
    size_t slot(int32_t tx, int32_t ty) const {
        return static_cast<size_t>(ty) * static_cast<size_t>(tiles_x_) + static_cast<size_t>(tx);
    }
    bool differs_from_published(const cov_grid_t *live, int32_t tx, int32_t ty) const;
    std::vector<Send> select_tiles(const cov_grid_t *live, bool full);
    void set_versions(const cov_grid_t *live, const std::vector<Send> &send, bool full);
    void send_tiles(const cov_grid_t *live, const std::vector<Send> &send, bool full, int64_t utime,
                    MapSink &sink);
    void keep_part(const cov_grid_t *live, int32_t tx, int32_t ty);
    void update_criteria(const cov_grid_t *live);
    void send_status(const cov_grid_t *live, const MapState &st, int64_t utime, MapSink &sink);

    GridPtr pub_; ///< the tiles as last published (sharing live's memory)
    const cov_region_t *region_;
    cov_objective_t objective_;
    int64_t period_us_;
    MapCounters &counters_;
    int32_t tiles_x_ = 0, tiles_y_ = 0;
    std::vector<cov_q16_t> ones_; ///< one tile of "nothing seen"
    int64_t next_publish_utime_ = 0;
    int64_t publication_ = 0;
    int64_t tile_seq_ = 0;
    int64_t epoch_ = 0;
    uint64_t live_pub_gen_ = 0;      ///< live's generation at the last publication
    std::vector<int64_t> version_;   ///< per tile, as published
    std::vector<uint8_t> requested_; ///< named by a repair request since the last publication
    bool any_requested_ = false;
    bool full_ = true;         ///< the first publication is a full one
    bool live_changed_ = true; ///< live written since the last publication
    bool have_criteria_ = false;
    bool parts_current_ = false; ///< every part was brought up to live at the last publication
    cov_criteria_t criteria_{};  ///< of live at the last publication
    std::vector<cov_criteria_part_t> parts_; ///< per tile, of live at parts_stamp_
    std::vector<uint64_t> parts_stamp_;      ///< live's tile stamp when its part was computed
    std::string status_error_;
};

} // namespace cov

#endif // COV_COVMAP_MAP_PUBLISHER_HPP
