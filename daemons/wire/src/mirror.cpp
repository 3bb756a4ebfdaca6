// mirror.cpp - see mirror.hpp.
#include "cov/wire/mirror.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

namespace cov {

TileMirror::Result TileMirror::refuse(std::string why) {
    invalid_++;
    last_error_ = std::move(why);
    return Result::kInvalid;
}

bool TileMirror::same_geometry(const coverage_tile_t &t) const {
    if (!grid_)
        return false;
    cov_grid_config_t tc{};
    return grid_config_from_tile(t, &tc, nullptr) &&
           same_grid_geometry(*cov_grid_config(grid_.get()), tc);
}

// An empty grid of t's geometry; the per-tile state follows its tile count.
bool TileMirror::make_grid(const coverage_tile_t &t) {
    cov_grid_config_t gc{};
    if (!grid_config_from_tile(t, &gc, &last_error_))
        return false;
    gc.cold_codec = cold_codec_;
    gc.cold_after_us = cold_codec_ ? cold_after_us_ : 0;
    gc.cold_cache_tiles = cold_codec_ ? cold_cache_tiles_ : 0;
    cov_grid_t *g = nullptr;
    const cov_status_t st = cov_grid_create(&gc, &g);
    if (st != COV_OK) {
        last_error_ = std::string("cov_grid_create for the tile's geometry: ") + cov_status_str(st);
        return false;
    }
    grid_.reset(g);
    tiles_x_ = cov_grid_tiles_x(g);
    tiles_y_ = cov_grid_tiles_y(g);
    const size_t n = static_cast<size_t>(tiles_x_) * static_cast<size_t>(tiles_y_);
    const bool table_fits =
        table_known_ && table_tx_ == tiles_x_ && table_ty_ == tiles_y_ && want_.size() == n;
    held_.assign(n, 0);
    counted_.assign(n, 0);
    missing_.assign(n, 0);
    missing_n_ = 0;
    if (table_fits) { // a table came first: everything it lists is missing now
        for (size_t i = 0; i < n; i++)
            if (want_[i] > 0) {
                missing_[i] = 1;
                missing_n_++;
            }
    } else {
        table_known_ = false;
        want_.assign(n, 0);
    }
    return true;
}

void TileMirror::new_epoch(int64_t epoch) {
    // versions of another covmap process mean nothing here: start empty
    epoch_ = epoch;
    if (grid_) {
        cov_grid_t *g = nullptr;
        const cov_status_t st = cov_grid_create(cov_grid_config(grid_.get()), &g);
        if (st != COV_OK) // no empty grid: drop the old one, the next tile makes one
            last_error_ = std::string("cov_grid_create for a new epoch: ") + cov_status_str(st);
        grid_.reset(st == COV_OK ? g : nullptr);
    }
    std::fill(held_.begin(), held_.end(), 0);
    std::fill(counted_.begin(), counted_.end(), 0);
    std::fill(want_.begin(), want_.end(), 0);
    std::fill(missing_.begin(), missing_.end(), 0);
    missing_n_ = 0;
    table_known_ = false;
    table_pub_ = table_seq_next_ = -1;
    newest_pub_ = -1;
    next_seq_ = -1;
    gap_counted_to_ = -1;
}

void TileMirror::clear_tile(int32_t tx, int32_t ty) {
    const size_t i = index(tx, ty);
    if (cov_grid_tile(grid_.get(), tx, ty)) {
        std::vector<cov_q16_t> ones(static_cast<size_t>(COV_TILE_CELLS) *
                                        static_cast<size_t>(cov_grid_levels_k(grid_.get())),
                                    COV_Q16_ONE);
        const cov_status_t st = cov_grid_tile_set(grid_.get(), tx, ty, ones.data());
        if (st != COV_OK) { // the tile keeps content no table lists: inexact until a full answer
            last_error_ = "clearing tile (" + std::to_string(tx) + ", " + std::to_string(ty) +
                          "): " + cov_status_str(st);
            table_known_ = false;
            return;
        }
    }
    held_[i] = 0;
    const bool miss = table_known_ && want_[i] > 0;
    if (miss != (missing_[i] != 0)) {
        missing_[i] = miss;
        missing_n_ += miss ? 1 : -1;
    }
}

// A grid for t: the one held, or (none yet, or a new geometry at the start of a
// full batch or an epoch) an empty one of t's geometry.
bool TileMirror::grid_for(const coverage_tile_t &t) {
    const bool fresh = t.epoch != epoch_;
    if (fresh)
        new_epoch(t.epoch);
    const bool full_start = t.full && t.batch_index == 0;
    if (grid_ && !((full_start || fresh) && !same_geometry(t)))
        return true;
    return make_grid(t);
}

// Loss events from the seq numbers: a jump beyond what was received or already
// counted, or a first tile that is not the start of its batch.
bool TileMirror::count_loss(const coverage_tile_t &t) {
    const bool lost =
        next_seq_ >= 0 ? t.seq > std::max(next_seq_, gap_counted_to_) : t.batch_index != 0;
    next_seq_ = t.seq + 1;
    gap_counted_to_ = std::max(gap_counted_to_, t.seq + 1);
    if (lost)
        gaps_++;
    return lost;
}

void TileMirror::count_lost_before(int64_t tile_seq_next) {
    if (next_seq_ >= 0 && tile_seq_next > std::max(next_seq_, gap_counted_to_))
        gaps_++;
    gap_counted_to_ = std::max(gap_counted_to_, tile_seq_next);
}

bool TileMirror::store(const coverage_tile_t &t, const std::vector<cov_q16_t> &v) {
    const size_t i = index(t.tx, t.ty);
    if (t.version > 0 && t.version < held_[i]) {
        stale_++; // an older version than the one held (reordered): keep ours
        return true;
    }
    const cov_status_t st = put_tile(t.tx, t.ty, v);
    if (st != COV_OK) {
        last_error_ = "tile (" + std::to_string(t.tx) + ", " + std::to_string(t.ty) +
                      "): storing it: " + cov_status_str(st);
        return false;
    }
    held_[i] = t.version;
    applied_++;
    if (table_known_) {
        const bool miss = want_[i] > 0 && held_[i] < want_[i];
        if (missing_[i] && !miss)
            repaired_++;
        if (miss != (missing_[i] != 0)) {
            missing_[i] = miss;
            missing_n_ += miss ? 1 : -1;
        }
    }
    return true;
}

// With cold tiles, a received tile is kept compressed at once: the planner
// reads the mirror only when it decides (once a track), and a fold's burst
// of tiles (thousands on a 2 km survey) would otherwise stay inflated for
// cold_after_s. A tile that does not shrink is kept as it is.
cov_status_t TileMirror::put_tile(int32_t tx, int32_t ty, const std::vector<cov_q16_t> &v) {
    if (cold_codec_) {
        const size_t n = v.size() * sizeof(cov_q16_t);
        z_scratch_.resize(cold_codec_->bound(n));
        z_work_.resize(n);
        const size_t len = cold_codec_->compress(v.data(), n, z_scratch_.data(), z_scratch_.size(),
                                                 z_work_.data());
        if (len > 0 && len < n)
            return cov_grid_tile_set_cold(grid_.get(), tx, ty, z_scratch_.data(), len);
    }
    return cov_grid_tile_set(grid_.get(), tx, ty, v.data());
}

TileMirror::Result TileMirror::apply(const coverage_tile_t &t) {
    if (!tile_format_supported(t, &last_error_)) {
        format_refused_++;
        invalid_++;
        return Result::kInvalid;
    }
    if (!tile_encoding_supported(t, &last_error_)) {
        encoding_refused_++;
        invalid_++;
        return Result::kInvalid;
    }
    if (t.k < COV_K_MIN || t.k > COV_K_MAX || static_cast<size_t>(t.k) != t.levels.size() ||
        t.n_values != COV_TILE_CELLS * t.k || t.batch_index < 0 || t.batch_index >= t.batch_size ||
        t.seq < 0 || t.version < 0 || t.publication < 0)
        return refuse("tile seq " + std::to_string(t.seq) + ": inconsistent sizes or ranges");
    if (epoch_ >= 0 && t.epoch < epoch_) { // from an older covmap process
        stale_++;
        return Result::kApplied;
    }
    if (!grid_for(t)) {
        invalid_++;
        return Result::kInvalid;
    }
    const bool lost = count_loss(t);
    if (!same_geometry(t) || t.tx < 0 || t.ty < 0 || t.tx >= tiles_x_ || t.ty >= tiles_y_)
        return refuse("tile (" + std::to_string(t.tx) + ", " + std::to_string(t.ty) +
                      "): not a tile of the mirror's grid");
    std::string err;
    if (!decode_tile_values(t, &decoded_, &err))
        return refuse("tile (" + std::to_string(t.tx) + ", " + std::to_string(t.ty) + "): " + err);
    if (!store(t, decoded_)) {
        invalid_++;
        return Result::kInvalid;
    }
    newest_pub_ = std::max(newest_pub_, t.publication);
    return lost ? Result::kGap : Result::kApplied;
}

// The table of s into want_ (and the per-tile state sized from it when there is
// no grid yet). false: undecodable, or another map's tile count.
bool TileMirror::take_table(const coverage_status_t &s) {
    std::vector<TileVersion> entries;
    std::string err;
    if (!decode_tile_table(s, &entries, &err) ||
        (grid_ && (s.tiles_x != tiles_x_ || s.tiles_y != tiles_y_))) {
        last_error_ = "status of publication " + std::to_string(s.publication) + ": " +
                      (err.empty() ? "a table of another tile count than the grid's" : err);
        return false;
    }
    const size_t n = static_cast<size_t>(s.tiles_x) * static_cast<size_t>(s.tiles_y);
    if (held_.size() != n) { // no grid yet: size the per-tile state from the table
        held_.assign(n, 0);
        counted_.assign(n, 0);
        missing_.assign(n, 0);
        missing_n_ = 0;
    }
    want_.assign(n, 0);
    for (const TileVersion &e : entries)
        want_[static_cast<size_t>(e.ty) * static_cast<size_t>(s.tiles_x) +
              static_cast<size_t>(e.tx)] = e.version;
    table_known_ = true;
    table_pub_ = s.publication;
    table_seq_next_ = s.tile_seq_next;
    table_tx_ = s.tiles_x;
    table_ty_ = s.tiles_y;
    return true;
}

// Held tiles the table does not list are all ones at its publication (unless
// they came from a later one): clear those that are not.
void TileMirror::clear_unlisted() {
    if (!grid_)
        return;
    const size_t nv =
        static_cast<size_t>(COV_TILE_CELLS) * static_cast<size_t>(cov_grid_levels_k(grid_.get()));
    size_t cursor = 0;
    int32_t tx = 0, ty = 0;
    std::vector<std::pair<int32_t, int32_t>> drop;
    while (cov_grid_next_tile(grid_.get(), &cursor, &tx, &ty)) {
        const size_t i = index(tx, ty);
        if (want_[i] != 0 || held_[i] > table_pub_)
            continue;
        bool ones = held_[i] == 0;
        if (ones) {
            const cov_q16_t *d = cov_grid_tile(grid_.get(), tx, ty);
            for (size_t k = 0; k < nv && ones; k++)
                ones = d[k] == COV_Q16_ONE;
        }
        if (!ones)
            drop.emplace_back(tx, ty);
    }
    for (const auto &d : drop) {
        clear_tile(d.first, d.second);
        cleared_++;
    }
}

bool TileMirror::check_status(const coverage_status_t &s) {
    if (epoch_ >= 0 && s.epoch < epoch_) { // from an older covmap process
        stale_++;
        return exact();
    }
    if (s.epoch != epoch_)
        new_epoch(s.epoch);
    count_lost_before(s.tile_seq_next);
    if (!take_table(s)) {
        tables_invalid_++;
        table_known_ = false;
        return false;
    }
    clear_unlisted();
    cool(s.utime);
    // missing and stale tiles
    missing_n_ = 0;
    for (size_t i = 0; i < want_.size(); i++) {
        const bool miss = want_[i] > 0 && held_[i] < want_[i];
        if (miss && !missing_[i])
            detected_++;
        missing_[i] = miss;
        missing_n_ += miss;
    }
    return exact();
}

// Every eighth of cold_after of message time, the tiles not written since
// go cold (cov_grid_cool). ENOMEM leaves them hot: more memory, same values.
void TileMirror::cool(int64_t utime) {
    if (!cold_codec_ || !grid_ || utime - last_cool_utime_ < cold_after_us_ / 8)
        return;
    last_cool_utime_ = utime;
    (void)cov_grid_cool(grid_.get(), utime, nullptr);
}

bool TileMirror::exact() const {
    return table_known_ && grid_ && tiles_x_ == table_tx_ && tiles_y_ == table_ty_ &&
           missing_n_ == 0 && newest_pub_ <= table_pub_ && next_seq_ <= table_seq_next_;
}

bool TileMirror::repair_request(int64_t utime, coverage_resync_t *out, const std::string &requester,
                                size_t max_tiles) {
    if (exact())
        return false;
    coverage_resync_t r;
    r.utime = utime;
    r.epoch = epoch_;
    r.publication = table_known_ ? table_pub_ : -1;
    r.full = false;
    r.tiles_x = table_known_ ? table_tx_ : tiles_x_;
    r.requester = requester;
    if (!table_known_ || (missing_n_ == 0 && !grid_)) {
        r.full = true;
    } else if (missing_n_ == 0) {
        return false; // tiles of a later publication arrived: wait for its status
    } else {
        for (size_t i = 0; i < missing_.size() && r.tiles.size() < std::max<size_t>(max_tiles, 1);
             i++)
            if (missing_[i])
                r.tiles.push_back(static_cast<int32_t>(i));
    }
    r.n_tiles = static_cast<int32_t>(r.tiles.size());
    requests_++;
    if (r.full)
        full_requests_++;
    *out = std::move(r);
    return true;
}

} // namespace cov
