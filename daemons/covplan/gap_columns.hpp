// gap_columns.hpp - the gap search's per-column sums (planner_adaptive.cpp),
// kept from one decision to the next.
//
// Per survey-grid column: the sum and count of the workspace cells' means
// E[W] on every row_step-th row. A column is summed again only when one of
// the map tiles it read has a newer stamp (a leg changes the columns near
// it), or for another map, geometry or row step; the reader token (grid.h)
// makes sure the stamps are this map's. Each column adds its rows in
// increasing order, as the search's row-major loop did: the same doubles.
//
// Not thread-safe; no I/O.
#ifndef COV_COVPLAN_GAP_COLUMNS_HPP
#define COV_COVPLAN_GAP_COLUMNS_HPP

#include <cstdint>
#include <vector>

#include "column_tiles.hpp"
#include "libcov/cov.h"
#include "pass_scorer.hpp"

namespace cov {

class GapColumns {
  public:
    /// (*sum)[ix], (*cnt)[ix] for each ix in cols (the others 0), on the
    /// scorer's survey grid (after sc.prepare(map)); both sized to its width.
    void sums(const cov_grid_t *map, const PassScorer &sc, int row_step,
              const std::vector<int32_t> &cols, std::vector<double> *sum, std::vector<double> *cnt);
    /// Columns summed so far (statistics, tests).
    size_t columns_summed() const { return summed_; }

  private:
    struct Column {
        bool ready = false;
        ColumnTiles read; ///< the map tiles it read
        double sum = 0, cnt = 0;
    };
    void begin(const cov_grid_t *map, const PassScorer &sc, int row_step);
    void sum_column(const PassScorer &sc, int32_t ix);

    const cov_grid_t *map_ = nullptr;
    cov_grid_config_t geom_{};
    int row_step_ = 0;
    std::vector<Column> cols_;
    size_t summed_ = 0;
};

} // namespace cov

#endif // COV_COVPLAN_GAP_COLUMNS_HPP
