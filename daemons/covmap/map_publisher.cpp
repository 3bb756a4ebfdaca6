// map_publisher.cpp - see map_publisher.hpp.
#include "map_publisher.hpp"

#include "cov/wire/tile_codec.hpp"

#include <algorithm>
#include <cstring>

namespace cov {

MapPublisher::MapPublisher(GridPtr published, const cov_region_t *region,
                           const cov_objective_t &objective, double publish_period_s,
                           MapCounters &counters)
    : pub_(std::move(published)), region_(region), objective_(objective),
      period_us_(static_cast<int64_t>(publish_period_s * 1e6)), counters_(counters) {
    tiles_x_ = cov_grid_tiles_x(pub_.get());
    tiles_y_ = cov_grid_tiles_y(pub_.get());
    const size_t n = static_cast<size_t>(tiles_x_) * static_cast<size_t>(tiles_y_);
    version_.assign(n, 0);
    requested_.assign(n, 0);
    ones_.assign(static_cast<size_t>(COV_TILE_CELLS) *
                     static_cast<size_t>(cov_grid_config(pub_.get())->levels.k),
                 COV_Q16_ONE);
}

int64_t MapPublisher::tile_version(int32_t tx, int32_t ty) const {
    if (tx < 0 || ty < 0 || tx >= tiles_x_ || ty >= tiles_y_)
        return 0;
    return version_[slot(tx, ty)];
}

int MapPublisher::on_resync(const coverage_resync_t &r) {
    ++counters_.resync_requests;
    if (r.full || epoch_ == 0 || r.epoch != epoch_ || r.tiles_x != tiles_x_ || r.n_tiles < 0 ||
        static_cast<size_t>(r.n_tiles) != r.tiles.size()) {
        ++counters_.resync_full;
        full_ = true;
        return -1;
    }
    const int64_t n = static_cast<int64_t>(tiles_x_) * tiles_y_;
    int queued = 0;
    for (int32_t idx : r.tiles) {
        if (idx < 0 || idx >= n || requested_[static_cast<size_t>(idx)])
            continue;
        requested_[static_cast<size_t>(idx)] = 1;
        any_requested_ = true;
        ++queued;
    }
    counters_.tiles_requested += queued;
    return queued;
}

bool MapPublisher::differs_from_published(const cov_grid_t *live, int32_t tx, int32_t ty) const {
    if (cov_grid_tile_same(live, pub_.get(), tx, ty))
        return false; // the same memory (or both nothing seen): no read, so no inflation
    const cov_q16_t *a = cov_grid_tile(live, tx, ty);
    const cov_q16_t *b = cov_grid_tile(pub_.get(), tx, ty);
    return std::memcmp(a ? a : ones_.data(), b ? b : ones_.data(), cov_grid_tile_bytes(live)) != 0;
}

// The tiles of this publication: changed ones (and in a full one every
// allocated tile of live), plus the unchanged ones a repair request named
// that are in the table. Afterwards the published copy equals live.
std::vector<MapPublisher::Send> MapPublisher::select_tiles(const cov_grid_t *live, bool full) {
    std::vector<Send> send;
    for (int32_t ty = 0; ty < tiles_y_; ty++)
        for (int32_t tx = 0; tx < tiles_x_; tx++) {
            const size_t i = slot(tx, ty);
            const bool asked = any_requested_ && requested_[i];
            const bool written = cov_grid_tile_generation(live, tx, ty) > live_pub_gen_;
            const bool changed = written && differs_from_published(live, tx, ty);
            if (written && !changed)
                keep_part(live, tx, ty);
            if (written && cov_grid_tile_share(pub_.get(), live, tx, ty) != COV_OK)
                status_error_ = "map tile share failed";
            if (full ? cov_grid_tile_allocated(live, tx, ty)
                     : (changed || (asked && version_[i] > 0))) {
                send.push_back({tx, ty, changed});
                if (!full && !changed)
                    ++counters_.tiles_resent;
            } else if (written && !changed) {
                ++counters_.tiles_unchanged;
            }
        }
    if (full && cov_grid_assign(pub_.get(), live) != COV_OK)
        status_error_ = "map tile share failed";
    if (any_requested_) {
        std::fill(requested_.begin(), requested_.end(), 0);
        any_requested_ = false;
    }
    // A full batch always carries at least one tile, so that a mirror that
    // needs a resync can recognise it even while the map is still empty.
    if (full && send.empty())
        send.push_back({0, 0, false});
    return send;
}

// A written tile takes this publication's number; after a full publication a
// tile live does not hold is all ones (version 0, not in the table).
void MapPublisher::set_versions(const cov_grid_t *live, const std::vector<Send> &send, bool full) {
    for (const Send &x : send)
        if (x.changed)
            version_[slot(x.tx, x.ty)] = publication_;
    if (!full)
        return;
    for (int32_t ty = 0; ty < tiles_y_; ty++)
        for (int32_t tx = 0; tx < tiles_x_; tx++)
            if (!cov_grid_tile_allocated(live, tx, ty))
                version_[slot(tx, ty)] = 0;
}

void MapPublisher::send_tiles(const cov_grid_t *live, const std::vector<Send> &send, bool full,
                              int64_t utime, MapSink &sink) {
    const cov_grid_config_t *gc = cov_grid_config(live);
    const int K = gc->levels.k;
    const size_t nv = static_cast<size_t>(COV_TILE_CELLS) * static_cast<size_t>(K);
    const int32_t n = static_cast<int32_t>(send.size());
    for (int32_t i = 0; i < n; i++) {
        const Send &x = send[static_cast<size_t>(i)];
        const cov_q16_t *a = cov_grid_tile(live, x.tx, x.ty);
        coverage_tile_t t;
        t.utime = utime;
        t.seq = tile_seq_++;
        t.publication = publication_;
        t.batch_size = n;
        t.batch_index = i;
        t.full = full;
        t.origin_x_m = gc->origin_x_m;
        t.origin_y_m = gc->origin_y_m;
        t.cell_m = gc->cell_m;
        t.width_cells = gc->width_cells;
        t.height_cells = gc->height_cells;
        t.k = K;
        t.levels.assign(gc->levels.w, gc->levels.w + K);
        t.tx = x.tx;
        t.ty = x.ty;
        encode_tile_values(a ? a : ones_.data(), nv, &t);
        t.epoch = epoch_;
        t.version = version_[slot(x.tx, x.ty)];
        sink.on_tile(t);
    }
}

// A tile written since the last publication but, byte for byte, the one
// published: its part (computed at that publication, on those bytes) still
// holds, so update_criteria() need not compute it again.
void MapPublisher::keep_part(const cov_grid_t *live, int32_t tx, int32_t ty) {
    const size_t i = slot(tx, ty);
    if (parts_current_ && i < parts_stamp_.size())
        parts_stamp_[i] = cov_grid_tile_generation(live, tx, ty);
}

// Per tile: only the tiles written since their part was computed.
void MapPublisher::update_criteria(const cov_grid_t *live) {
    parts_current_ = false;
    if (!live_changed_ && have_criteria_)
        return;
    const size_t n_slots = static_cast<size_t>(tiles_x_) * static_cast<size_t>(tiles_y_);
    if (parts_.size() != n_slots) {
        parts_.assign(n_slots, cov_criteria_part_t{0.0, 0, 0});
        parts_stamp_.assign(n_slots, 0);
    }
    for (int32_t ty = 0; ty < tiles_y_; ty++)
        for (int32_t tx = 0; tx < tiles_x_; tx++) {
            const size_t i = slot(tx, ty);
            const uint64_t st = cov_grid_tile_generation(live, tx, ty);
            if (st == parts_stamp_[i])
                continue;
            if (cov_criteria_tile_part(live, region_, &objective_, tx, ty, &parts_[i]) != COV_OK)
                status_error_ = "coverage criteria of a tile failed";
            parts_stamp_[i] = st;
        }
    if (cov_criteria_from_parts(parts_.data(), n_slots, region_, &objective_, &criteria_) != COV_OK)
        status_error_ = "coverage criteria failed";
    have_criteria_ = true;
    parts_current_ = true;
}

void MapPublisher::publish(const cov_grid_t *live, const MapState &st, int64_t utime,
                           MapSink &sink) {
    const bool full = full_;
    if (epoch_ == 0)
        epoch_ = std::max<int64_t>(utime, 1);
    const std::vector<Send> send = select_tiles(live, full);
    ++publication_;
    set_versions(live, send, full);
    send_tiles(live, send, full, utime, sink);
    full_ = false;
    live_pub_gen_ = cov_grid_generation(live);
    update_criteria(live);
    live_changed_ = false;
    send_status(live, st, utime, sink);
    next_publish_utime_ = utime + period_us_;
}

void MapPublisher::send_status(const cov_grid_t *live, const MapState &st, int64_t utime,
                               MapSink &sink) {
    const cov_criteria_t &c = criteria_;
    coverage_status_t s{};
    s.utime = utime;
    s.publication = publication_;
    s.tile_seq_next = tile_seq_;
    s.windows_folded = st.windows_folded;
    s.last_window_id = st.last_window_id;
    s.cells = static_cast<int64_t>(c.cells);
    s.cells_seen = static_cast<int64_t>(c.cells_seen);
    s.mean_confidence = c.mean;
    s.frac16 = c.frac16;
    s.met16 = c.met16;
    s.met17 = c.met17;
    s.w_thresh = objective_.w_thresh;
    s.p2 = objective_.p2;
    s.p1 = objective_.p1;
    s.w_avg = objective_.w_avg;
    s.tiles = static_cast<int64_t>(cov_grid_tiles_allocated(live));
    const cov_grid_t *grids[3] = {live, st.base, pub_.get()}; // a shared tile counted once
    s.memory_bytes = static_cast<int64_t>(cov_grid_memory_bytes_of(grids, 3) + st.undo_bytes);
    s.provisional_legs = st.provisional_legs;
    put_counters(counters_, &s);
    s.last_error = status_error_;
    s.epoch = epoch_;
    std::vector<TileVersion> table;
    for (int32_t ty = 0; ty < tiles_y_; ty++)
        for (int32_t tx = 0; tx < tiles_x_; tx++)
            if (version_[slot(tx, ty)] > 0)
                table.push_back({tx, ty, version_[slot(tx, ty)]});
    encode_tile_table(tiles_x_, tiles_y_, std::move(table), &s);
    sink.on_status(s);
}

bool MapPublisher::check(const cov_grid_t *live, const cov_criteria_t &c, std::string *why) const {
    const char *w = nullptr;
    if (have_criteria_ && !live_changed_ &&
        (c.cells != criteria_.cells || c.cells_seen != criteria_.cells_seen ||
         c.mean != criteria_.mean || c.frac16 != criteria_.frac16 || c.met16 != criteria_.met16 ||
         c.met17 != criteria_.met17))
        w = "incremental criteria differ from a full evaluation";
    // every tile not written since the last publication is, byte for byte,
    // the one published (else a changed tile could go unsent)
    for (int32_t ty = 0; publication_ > 0 && !w && ty < tiles_y_; ty++)
        for (int32_t tx = 0; !w && tx < tiles_x_; tx++)
            if (cov_grid_tile_generation(live, tx, ty) <= live_pub_gen_ &&
                differs_from_published(live, tx, ty))
                w = "a tile unwritten since the last publication differs from the published one";
    if (w && why)
        *why = w;
    return w == nullptr;
}

} // namespace cov
