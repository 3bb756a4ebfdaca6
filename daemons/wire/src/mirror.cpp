// mirror.cpp - see mirror.hpp.
#include "cov/wire/mirror.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace cov {

bool TileMirror::same_geometry(const coverage_tile_t &t) const {
    if (!grid_)
        return false;
    cov_grid_config_t tc{};
    return grid_config_from_tile(t, &tc, nullptr) &&
           same_grid_geometry(*cov_grid_config(grid_), tc);
}

// An empty grid of t's geometry; the per-tile state follows its tile count.
bool TileMirror::make_grid(const coverage_tile_t &t) {
    cov_grid_config_t gc{};
    if (!grid_config_from_tile(t, &gc, nullptr))
        return false;
    cov_grid_t *g = nullptr;
    if (cov_grid_create(&gc, &g) != COV_OK)
        return false;
    cov_grid_destroy(grid_);
    grid_ = g;
    tiles_x_ = cov_grid_tiles_x(g);
    tiles_y_ = cov_grid_tiles_y(g);
    const size_t n = static_cast<size_t>(tiles_x_) * static_cast<size_t>(tiles_y_);
    const bool table_fits =
        table_known_ && table_tx_ == tiles_x_ && table_ty_ == tiles_y_ && want_.size() == n;
    held_.assign(n, 0);
    counted_.assign(n, 0);
    in_batch_.assign(n, 0);
    if (table_fits) { // a table came first: everything it lists is missing now
        missing_.assign(n, 0);
        missing_n_ = 0;
        for (size_t i = 0; i < n; i++)
            if (want_[i] > 0) {
                missing_[i] = 1;
                missing_n_++;
            }
    } else {
        table_known_ = false;
        want_.assign(n, 0);
        missing_.assign(n, 0);
        missing_n_ = 0;
    }
    return true;
}

void TileMirror::new_epoch(int64_t epoch) {
    // versions of another covmap process mean nothing here: start empty
    epoch_ = epoch;
    if (grid_) {
        cov_grid_t *g = nullptr;
        if (cov_grid_create(cov_grid_config(grid_), &g) == COV_OK) {
            cov_grid_destroy(grid_);
            grid_ = g;
        }
    }
    std::fill(held_.begin(), held_.end(), 0);
    std::fill(counted_.begin(), counted_.end(), 0);
    std::fill(want_.begin(), want_.end(), 0);
    std::fill(missing_.begin(), missing_.end(), 0);
    std::fill(in_batch_.begin(), in_batch_.end(), 0);
    missing_n_ = 0;
    table_known_ = false;
    table_pub_ = table_seq_next_ = -1;
    newest_pub_ = -1;
    next_seq_ = -1;
    publication_ = -1;
    batch_next_ = 0;
    in_full_ = false;
    needs_resync_ = true;
    gap_counted_to_ = -1;
}

void TileMirror::clear_tile(int32_t tx, int32_t ty) {
    const size_t i =
        static_cast<size_t>(ty) * static_cast<size_t>(tiles_x_) + static_cast<size_t>(tx);
    if (cov_grid_tile(grid_, tx, ty)) {
        std::vector<cov_q16_t> ones(static_cast<size_t>(COV_TILE_CELLS) *
                                        static_cast<size_t>(cov_grid_levels_k(grid_)),
                                    COV_Q16_ONE);
        cov_grid_tile_set(grid_, tx, ty, ones.data());
    }
    held_[i] = 0;
    const bool miss = table_known_ && want_[i] > 0;
    if (miss != (missing_[i] != 0)) {
        missing_[i] = miss;
        missing_n_ += miss ? 1 : -1;
    }
}

TileMirror::Result TileMirror::apply(const coverage_tile_t &t) {
    if (t.k < COV_K_MIN || t.k > COV_K_MAX || static_cast<size_t>(t.k) != t.levels.size() ||
        t.n_values != COV_TILE_CELLS * t.k || t.batch_index < 0 || t.batch_index >= t.batch_size ||
        t.seq < 0 || t.version < 0 || t.publication < 0) {
        needs_resync_ = true;
        invalid_++;
        return Result::kInvalid;
    }
    if (epoch_ >= 0 && t.epoch < epoch_) { // from an older covmap process
        stale_++;
        return Result::kApplied;
    }
    const bool fresh = t.epoch != epoch_;
    if (fresh)
        new_epoch(t.epoch);
    const bool full_start = t.full && t.batch_index == 0;
    if (!grid_ || ((full_start || fresh) && !same_geometry(t))) {
        // any tile carries the geometry: start from an empty map of it
        if (!make_grid(t)) {
            needs_resync_ = true;
            invalid_++;
            return Result::kInvalid;
        }
    }
    // sequence check
    bool gap = next_seq_ >= 0 && t.seq != next_seq_;
    const bool lost =
        next_seq_ >= 0 ? t.seq > std::max(next_seq_, gap_counted_to_) : t.batch_index != 0;
    if (t.publication != publication_) {
        if (t.batch_index != 0)
            gap = true; // the start of this batch was lost
        if (publication_ >= 0 && batch_next_ != 0)
            gap = true; // previous batch incomplete
        publication_ = t.publication;
        in_full_ = false;
    } else if (t.batch_index != batch_next_) {
        gap = true;
    }
    if (full_start) {
        in_full_ = true;
        std::fill(in_batch_.begin(), in_batch_.end(), 0);
    }
    next_seq_ = t.seq + 1;
    batch_next_ = t.batch_index + 1 == t.batch_size ? 0 : t.batch_index + 1;
    if (t.seq + 1 > gap_counted_to_)
        gap_counted_to_ = t.seq + 1;
    if (lost)
        gaps_++;
    if (!same_geometry(t) || t.tx < 0 || t.ty < 0 || t.tx >= tiles_x_ || t.ty >= tiles_y_) {
        needs_resync_ = true;
        in_full_ = false;
        invalid_++;
        return Result::kInvalid;
    }
    std::vector<cov_q16_t> v;
    if (!decode_tile_values(t, &v, nullptr)) {
        needs_resync_ = true;
        in_full_ = false;
        invalid_++;
        return Result::kInvalid;
    }
    const size_t i =
        static_cast<size_t>(t.ty) * static_cast<size_t>(tiles_x_) + static_cast<size_t>(t.tx);
    if (t.version > 0 && t.version < held_[i]) {
        stale_++; // an older version than the one held (reordered): keep ours
    } else {
        if (cov_grid_tile_set(grid_, t.tx, t.ty, v.data()) != COV_OK) {
            needs_resync_ = true;
            in_full_ = false;
            invalid_++;
            return Result::kInvalid;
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
    }
    if (t.publication > newest_pub_)
        newest_pub_ = t.publication;
    if (in_full_)
        in_batch_[i] = 1;
    if (gap) {
        needs_resync_ = true;
        in_full_ = false;
    }
    if (t.batch_index + 1 == t.batch_size) {
        if (in_full_ && !gap) {
            // a complete full batch: the whole map; what it did not carry is all ones
            size_t cursor = 0;
            int32_t tx = 0, ty = 0;
            std::vector<std::pair<int32_t, int32_t>> drop;
            while (cov_grid_next_tile(grid_, &cursor, &tx, &ty))
                if (!in_batch_[static_cast<size_t>(ty) * static_cast<size_t>(tiles_x_) +
                               static_cast<size_t>(tx)])
                    drop.emplace_back(tx, ty);
            for (const auto &d : drop)
                clear_tile(d.first, d.second);
            needs_resync_ = false;
        }
        in_full_ = false;
    }
    return gap ? Result::kGap : Result::kApplied;
}

bool TileMirror::check_status(int64_t tile_seq_next) {
    if (next_seq_ < 0 ? tile_seq_next > 0 : tile_seq_next != next_seq_) {
        if (next_seq_ >= 0 && tile_seq_next > std::max(next_seq_, gap_counted_to_))
            gaps_++;
        if (tile_seq_next > gap_counted_to_)
            gap_counted_to_ = tile_seq_next;
        needs_resync_ = true;
        return false;
    }
    return true;
}

bool TileMirror::check_status(const coverage_status_t &s) {
    if (epoch_ >= 0 && s.epoch < epoch_) { // from an older covmap process
        stale_++;
        return exact();
    }
    if (s.epoch != epoch_)
        new_epoch(s.epoch);
    check_status(s.tile_seq_next); // the sequence verdict and lost last tiles

    std::vector<TileVersion> entries;
    if (!decode_tile_table(s, &entries, nullptr) ||
        (grid_ && (s.tiles_x != tiles_x_ || s.tiles_y != tiles_y_))) {
        tables_invalid_++;
        table_known_ = false;
        return false;
    }
    const size_t n = static_cast<size_t>(s.tiles_x) * static_cast<size_t>(s.tiles_y);
    if (held_.size() != n) { // no grid yet: size the per-tile state from the table
        held_.assign(n, 0);
        counted_.assign(n, 0);
        in_batch_.assign(n, 0);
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
    // held tiles the table does not list are all ones at this publication
    // (unless they came from a later one)
    if (grid_) {
        const size_t nv =
            static_cast<size_t>(COV_TILE_CELLS) * static_cast<size_t>(cov_grid_levels_k(grid_));
        size_t cursor = 0;
        int32_t tx = 0, ty = 0;
        std::vector<std::pair<int32_t, int32_t>> drop;
        while (cov_grid_next_tile(grid_, &cursor, &tx, &ty)) {
            const size_t i =
                static_cast<size_t>(ty) * static_cast<size_t>(tiles_x_) + static_cast<size_t>(tx);
            if (want_[i] != 0 || held_[i] > table_pub_)
                continue;
            bool ones = held_[i] == 0;
            if (ones) {
                const cov_q16_t *d = cov_grid_tile(grid_, tx, ty);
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
    // missing and stale tiles
    missing_n_ = 0;
    for (size_t i = 0; i < n; i++) {
        const bool miss = want_[i] > 0 && held_[i] < want_[i];
        if (miss && !missing_[i])
            detected_++;
        missing_[i] = miss;
        missing_n_ += miss;
    }
    return exact();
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
