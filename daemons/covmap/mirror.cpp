// mirror.cpp - see mirror.hpp.
#include "mirror.hpp"

#include "tile_codec.hpp"

#include <cmath>
#include <cstring>
#include <vector>

namespace cov {

bool TileMirror::same_geometry(const coverage_tile_t& t) const
{
    if (!grid_) return false;
    const cov_grid_config_t* g = cov_grid_config(grid_);
    if (g->origin_x_m != t.origin_x_m || g->origin_y_m != t.origin_y_m || g->cell_m != t.cell_m ||
        g->width_cells != t.width_cells || g->height_cells != t.height_cells || g->levels.k != t.k)
        return false;
    for (int k = 0; k < t.k; k++)
        if (g->levels.w[k] != t.levels[static_cast<size_t>(k)]) return false;
    return true;
}

TileMirror::Result TileMirror::apply(const coverage_tile_t& t)
{
    if (t.k < COV_K_MIN || t.k > COV_K_MAX || static_cast<size_t>(t.k) != t.levels.size() ||
        t.n_values != COV_TILE_CELLS * t.k ||
        t.batch_index < 0 || t.batch_index >= t.batch_size || t.seq < 0) {
        needs_resync_ = true;
        return Result::kInvalid;
    }
    bool gap = next_seq_ >= 0 && t.seq != next_seq_;
    if (t.publication != publication_) {
        if (t.batch_index != 0) gap = true;  // the start of this batch was lost
        if (publication_ >= 0 && batch_next_ != 0) gap = true;  // previous batch incomplete
        publication_ = t.publication;
        in_full_ = t.full && t.batch_index == 0;
    } else if (t.batch_index != batch_next_) {
        gap = true;
    }
    if (t.full && t.batch_index == 0) {
        // a full batch: start from an empty map of the carried geometry
        if (!same_geometry(t)) {
            cov_grid_config_t gc{};
            gc.origin_x_m = t.origin_x_m;
            gc.origin_y_m = t.origin_y_m;
            gc.cell_m = t.cell_m;
            gc.width_cells = t.width_cells;
            gc.height_cells = t.height_cells;
            if (cov_levels_make(t.k, t.levels.data(), &gc.levels) != COV_OK) {
                needs_resync_ = true;
                return Result::kInvalid;
            }
            cov_grid_t* g = nullptr;
            if (cov_grid_create(&gc, &g) != COV_OK) {
                needs_resync_ = true;
                return Result::kInvalid;
            }
            cov_grid_destroy(grid_);
            grid_ = g;
        } else {
            cov_grid_t* g = nullptr;
            if (cov_grid_create(cov_grid_config(grid_), &g) == COV_OK) {
                cov_grid_destroy(grid_);
                grid_ = g;
            }
        }
        in_full_ = true;
    }
    if (!grid_ || !same_geometry(t)) {
        needs_resync_ = true;
        next_seq_ = t.seq + 1;
        batch_next_ = t.batch_index + 1 == t.batch_size ? 0 : t.batch_index + 1;
        return Result::kInvalid;
    }
    std::vector<cov_q16_t> v;
    if (!decode_tile_values(t, &v, nullptr)) {
        needs_resync_ = true;
        return Result::kInvalid;
    }
    if (cov_grid_tile_set(grid_, t.tx, t.ty, v.data()) != COV_OK) {
        needs_resync_ = true;
        return Result::kInvalid;
    }
    applied_++;
    next_seq_ = t.seq + 1;
    if (gap) {
        gaps_++;
        needs_resync_ = true;
        in_full_ = false;
    }
    if (t.batch_index + 1 == t.batch_size) {
        batch_next_ = 0;
        if (in_full_ && !gap) needs_resync_ = false;  // a complete full batch
        in_full_ = false;
    } else {
        batch_next_ = t.batch_index + 1;
    }
    return gap ? Result::kGap : Result::kApplied;
}

bool TileMirror::check_status(int64_t tile_seq_next)
{
    if (next_seq_ < 0 ? tile_seq_next > 0 : tile_seq_next != next_seq_) {
        if (next_seq_ >= 0 && tile_seq_next > next_seq_) gaps_++;
        needs_resync_ = true;
        return false;
    }
    return true;
}

}  // namespace cov
