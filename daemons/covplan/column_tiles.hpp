// column_tiles.hpp - what a cached column of the planner read: the map tiles
// under its cells and the map's generation then, so that the column is
// recomputed exactly when one of those tiles has a newer stamp (the pass
// scorer's column cache, the gap search's column sums).
//
// Not thread-safe; no I/O.
#ifndef COV_COVPLAN_COLUMN_TILES_HPP
#define COV_COVPLAN_COLUMN_TILES_HPP

#include <algorithm>
#include <cstdint>
#include <vector>

#include "libcov/cov.h"

namespace cov {

class ColumnTiles {
  public:
    /// Start reading the column from map (forgets the tiles read before).
    void begin(const cov_grid_t *map) {
        tiles_.clear();
        gen_ = cov_grid_generation(map);
        tx_n_ = static_cast<uint32_t>(cov_grid_tiles_x(map));
    }
    /// The column read map cell (mx, my).
    void add(int32_t mx, int32_t my) {
        const uint32_t t = static_cast<uint32_t>(my / COV_TILE_SIDE) * tx_n_ +
                           static_cast<uint32_t>(mx / COV_TILE_SIDE);
        if (tiles_.empty() || tiles_.back() != t)
            tiles_.push_back(t);
    }
    /// Done reading: each tile once.
    void end() {
        std::sort(tiles_.begin(), tiles_.end());
        tiles_.erase(std::unique(tiles_.begin(), tiles_.end()), tiles_.end());
    }
    /// A tile the column read has a newer stamp in map (the map begin() read).
    bool changed(const cov_grid_t *map) const {
        for (uint32_t t : tiles_)
            if (cov_grid_tile_generation(map, static_cast<int32_t>(t % tx_n_),
                                         static_cast<int32_t>(t / tx_n_)) > gen_)
                return true;
        return false;
    }

  private:
    std::vector<uint32_t> tiles_; ///< ty * tiles_x + tx
    uint64_t gen_ = 0;
    uint32_t tx_n_ = 1;
};

} // namespace cov

#endif // COV_COVPLAN_COLUMN_TILES_HPP
