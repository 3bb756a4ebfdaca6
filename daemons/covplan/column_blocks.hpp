// column_blocks.hpp - the storage of the scorer's per-column cache: blocks of
// kCols adjacent grid columns, each allocated when a column of it is first
// filled and held up to a byte budget.
//
// Inside a block the values are laid out row by row (a candidate reads the
// cache along grid rows, so the cells of a row within a block are adjacent).
// Only the blocks a survey reaches are allocated: a 2 km wide grid at 0.5 m is
// 66 blocks, of which a decision reads the ~10 around the frontier. When the
// blocks held exceed the budget, the least recently used block that the
// current use does not need is dropped, and the caller is told which columns
// lost their values (they are filled again when read). Dropping a block
// changes what is recomputed, never a value: the same decisions with any budget.
//
// Not thread-safe; no I/O.
#ifndef COV_COVPLAN_COLUMN_BLOCKS_HPP
#define COV_COVPLAN_COLUMN_BLOCKS_HPP

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace cov {

class ColumnBlocks {
  public:
    static constexpr int kShift = 6;
    static constexpr int kCols = 1 << kShift; ///< grid columns per block
    /// The rows of each array: means on every cached row, the map cell's
    /// cell_values q16 values on the prediction rows, ent_per_cell entropies
    /// on the EER rows.
    struct Dims {
        size_t mean_rows = 0, pred_rows = 0, eer_rows = 0, ent_per_cell = 0, cell_values = 0;
        bool operator==(const Dims &o) const {
            return mean_rows == o.mean_rows && pred_rows == o.pred_rows && eer_rows == o.eer_rows &&
                   ent_per_cell == o.ent_per_cell && cell_values == o.cell_values;
        }
    };

    /// For a grid of width_cols columns. Returns false, having dropped every
    /// block, if the width or the dimensions changed. budget_bytes: 0 = no limit.
    bool configure(int width_cols, const Dims &d, size_t budget_bytes) {
        const size_t n = static_cast<size_t>((width_cols + kCols - 1) >> kShift);
        const bool same = d == dims_ && n == blocks_.size();
        if (!same) {
            blocks_.clear();
            blocks_.resize(n);
            held_ = 0;
        }
        dims_ = d;
        budget_blocks_ = budget_bytes == 0 ? n : std::max<size_t>(1, budget_bytes / block_bytes());
        return same;
    }

    /// Hold the blocks of columns [c0, c1] for the current use (allocating the
    /// missing ones; std::bad_alloc on no memory); drop least recently used
    /// others over the budget, calling dropped(first_col, last_col) for each.
    template <class Dropped> void hold(int c0, int c1, Dropped &&dropped) {
        tick_++;
        for (int b = c0 >> kShift; b <= (c1 >> kShift); b++) {
            std::unique_ptr<Block> &blk = blocks_[static_cast<size_t>(b)];
            if (!blk) {
                blk = std::make_unique<Block>();
                blk->mean.resize(dims_.mean_rows * kCols);
                blk->pred.resize(dims_.pred_rows * kCols * dims_.cell_values);
                blk->ent.resize(dims_.eer_rows * kCols * dims_.ent_per_cell);
                held_++;
            }
            blk->used = tick_;
        }
        while (held_ > budget_blocks_) {
            size_t lru = blocks_.size();
            for (size_t b = 0; b < blocks_.size(); b++)
                if (blocks_[b] && blocks_[b]->used < tick_ &&
                    (lru == blocks_.size() || blocks_[b]->used < blocks_[lru]->used))
                    lru = b;
            if (lru == blocks_.size())
                break; // every block held is needed now: over the budget for this use
            blocks_[lru].reset();
            held_--;
            dropped(static_cast<int>(lru) << kShift, (static_cast<int>(lru) << kShift) + kCols - 1);
        }
    }

    /// Calls f(from, to) for the pieces of [c0, c1] that each lie in one block, in order.
    template <class F> static void pieces(int c0, int c1, F &&f) {
        for (int a = c0; a <= c1;) {
            const int b = std::min(c1, a | (kCols - 1));
            f(a, b);
            a = b + 1;
        }
    }
    /// The first column of the block holding ix.
    static int block_start(int ix) { return ix & ~(kCols - 1); }

    /// Row r of the means of the block holding column ix: index it by ix - block_start(ix).
    double *mean_row(int ix, size_t r) const { return &block(ix).mean[r * kCols]; }
    double &mean(int ix, size_t r) const { return mean_row(ix, r)[ix & (kCols - 1)]; }
    /// The values of cell ix on prediction row r (cell_values of them).
    uint16_t *pred(int ix, size_t r) const {
        return &block(ix)
                    .pred[(r * kCols + static_cast<size_t>(ix & (kCols - 1))) * dims_.cell_values];
    }
    /// The first of cell ix's ent_per_cell values on EER row r.
    double *ent(int ix, size_t r) const {
        return &block(ix)
                    .ent[(r * kCols + static_cast<size_t>(ix & (kCols - 1))) * dims_.ent_per_cell];
    }
    size_t blocks_held() const { return held_; }
    size_t block_bytes() const {
        return sizeof(Block) +
               (dims_.mean_rows + dims_.eer_rows * dims_.ent_per_cell) * kCols * sizeof(double) +
               dims_.pred_rows * kCols * dims_.cell_values * sizeof(uint16_t);
    }

  private:
    struct Block {
        std::vector<double> mean;   ///< [row][column in block]
        std::vector<uint16_t> pred; ///< [prediction row][column in block][cell_values]
        std::vector<double> ent;    ///< [EER row][column in block][ent_per_cell]
        uint64_t used = 0;          ///< tick of the latest hold() that needed it
    };
    Block &block(int ix) const { return *blocks_[static_cast<size_t>(ix >> kShift)]; }

    std::vector<std::unique_ptr<Block>> blocks_;
    Dims dims_;
    size_t held_ = 0, budget_blocks_ = 0;
    uint64_t tick_ = 0;
};

} // namespace cov

#endif // COV_COVPLAN_COLUMN_BLOCKS_HPP
