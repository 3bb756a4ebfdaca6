// pass_scorer.hpp - candidate scoring: what one predicted pass along a leg adds
// to the map (eqs. 30, 32) and the predicted mean confidence of a strip of the
// workspace after it (the left side of (33)).
//
// A pass at offset d, heading north or south, is predicted under the drift
// model (drift_model.hpp): in along-track band b the vehicle flies at
// d + e_b with cross-track std sigma_b. The scorer turns that into a look
// table [band][cell offset] -> K miss probabilities (cov_look_miss_exact),
// rebuilt (per direction, both kept) when the drift model changes.
//
// Survey grid: the scorer works on a grid aligned with the legs (leg_geometry.hpp:
// x cross-track, y along-track), the map's grid turned to the survey heading,
// with the map's cell size. A survey-grid cell reads the map cell under its
// centre (nearest cell: a prediction, not a claim; the criteria are always
// evaluated on the map itself). At heading 0 the survey grid is the map's grid
// and every cell is read as before, bit for bit.
//
// A pass covers only the rows of its leg (a partial leg: its span), and its
// along-track bands count from the leg's own start (drift_model.hpp).
//
// It caches what depends on the map cell only, filled one grid column at a
// time when a candidate first reads it: the cell mean E[W] (rows of the
// workspace), on the EER rows the K+1 entropies H(E[max(v, W)]) of
// cov_eer_from_look for a look in each bin, and on the prediction rows the K
// values of the map cell under the survey cell (COV_Q16_ONE for a cell without
// a tile, which fuses to the look itself): a prediction neither turns the frame
// again nor reads the map, whose cold tiles a 2 km candidate's rows would
// otherwise inflate again and again (each candidate sweeps more tiles than
// the grid's read cache holds).
// A candidate then costs O(K) per cell instead of O(K^2) + 2(K+1) log2, and the
// ~40 candidates of a decision share the work. A column stays filled from one
// decision to the next while none of the map tiles it read has a newer stamp
// (a leg changes the columns near it; a reader token, grid.h, makes sure the
// stamps are the same map's). The same doubles in the same order as
// cov_eer_from_look / cov_hist_mean: the same decisions as without the cache.
// The cache is held in blocks of 64 columns, laid out row by row inside a
// block (column_blocks.hpp), up to [plan] scorer_cache_mb: only the columns a
// survey reaches take memory, and a big map's cache stays bounded.
//
// Along-track sampling: a candidate reads the rows iy % n == 0 (the strip's
// means), predicts on iy % (eval_row_step n) == 0 and takes the EER on twice
// that, n the smallest stride that keeps a full leg's rows within [plan]
// max_scan_rows (1 for the default survey's 680-row legs: every row, as
// before). A prediction, not a claim: the criteria and the stopping rule
// read every cell of the map itself; only a long leg's decision is cheaper.
//
// Not thread-safe; no I/O; never throws after construction.
#ifndef COV_COVPLAN_PASS_SCORER_HPP
#define COV_COVPLAN_PASS_SCORER_HPP

#include <cmath>
#include <cstdint>
#include <vector>

#include "column_blocks.hpp"
#include "column_tiles.hpp"
#include "drift_model.hpp"
#include "leg_geometry.hpp"
#include "libcov/cov.h"
#include "libcov/handles.hpp"
#include "plan_types.hpp"

namespace cov {

/// The score of one candidate pass.
struct PassScore {
    double benefit_bits = 0; ///< B(d): expected entropy reduction over the cells looked at
    double area_mean = 0;    ///< predicted mean confidence over the strip (1 if empty)
    double area_cells = 0;   ///< workspace cells in the strip
};

/// The strip A of (33): the workspace cells with x in (x_from_m, x_to_m] and
/// y in [y_from_m, y_to_m) (m, survey frame; the bounds may be infinite).
struct Strip {
    double x_from_m = -INFINITY, x_to_m = INFINITY;
    double y_from_m = -INFINITY, y_to_m = INFINITY;
};

class PassScorer {
  public:
    /// curve and ws are borrowed and must outlive the scorer.
    PassScorer(const PlanConfig &cfg, const cov_curve_t *curve, const cov_workspace_t *ws,
               const LegGeometry &legs);

    /// Adopt the map's geometry and levels (rebuilding the look model and the
    /// workspace region when they change). false: the map cannot be planned on.
    bool prepare(const cov_grid_t *map);
    /// Forget the columns of the cache whose map tiles changed since they were
    /// filled (all of them for another map): call whenever the map may have changed.
    void begin_decision(const cov_grid_t *map);
    /// Score a pass at offset d_m heading north or south, with the strip
    /// x in (x_from_m, x_to_m] (x_from_m may be -INFINITY). false if d is
    /// outside the grid or the map cannot be planned on.
    bool score(const cov_grid_t *map, double d_m, bool north, double x_from_m, double x_to_m,
               PassScore *out);
    /// The same for a leg over span (a partial leg looks only at its rows)
    /// with the strip a.
    bool score(const cov_grid_t *map, double d_m, bool north, const Strip &a, const LegSpan &span,
               PassScore *out);
    /// The same for a leg flown as pieces (in increasing y, not empty: a line
    /// the workspace cuts, leg_clipper.hpp): only the pieces' rows are looked
    /// at, each piece's bands from its own start.
    bool score(const cov_grid_t *map, double d_m, bool north, const Strip &a,
               const std::vector<LegSpan> &pieces, PassScore *out);
    /// The along-track extent [*y_lo_m, *y_hi_m] (row edges, m) of the rows of
    /// the full leg where the mean of the workspace cells with centres in
    /// [x_lo_m, x_hi_m] is below `below`. false (outputs unchanged) if no row is.
    bool low_rows(const cov_grid_t *map, double x_lo_m, double x_hi_m, double below, double *y_lo_m,
                  double *y_hi_m);

    /// Fold the smoothed trajectory of a track flown at offset_m over span (see DriftModel).
    void observe(const std::vector<cov_pose_sample_t> &smoothed, double offset_m, bool north,
                 const LegSpan &span);
    const DriftModel &drift() const { return drift_; }
    /// Columns filled so far (statistics: how much the cache saved)
    size_t columns_filled() const { return columns_filled_; }
    /// Blocks of the column cache held now, and the bytes of one (statistics)
    size_t cache_blocks_held() const { return cache_.blocks_held(); }
    size_t cache_block_bytes() const { return cache_.block_bytes(); }
    const cov_grid_config_t &grid() const { return geom_; }
    /// The along-track stride n (rows; after prepare(), 1 before).
    int row_stride() const { return row_stride_; }
    const cov_levels_t &levels() const { return levels_; }
    /// The workspace's cells on the map's grid (nullptr before prepare()).
    const cov_region_t *region() const { return region_.get(); }
    /// Whether survey-grid cell (ix, iy) is a workspace cell; if so *cell
    /// receives the map cell under it (nullptr: never looked at). After prepare().
    bool survey_cell(const cov_grid_t *map, int32_t ix, int32_t iy, const cov_q16_t **cell) const;
    /// Whether survey-grid cell (ix, iy) is a workspace cell; if so (*mx, *my)
    /// receives the map cell under it. After prepare().
    bool workspace_map_cell(int32_t ix, int32_t iy, int32_t *mx, int32_t *my) const;

  private:
    /// One grid row's contribution to a candidate.
    struct RowScan {
        const cov_grid_t *map;
        bool north;
        int jd, c0, c1;
        Strip a;
        LegSpan span;                       ///< from the first piece's start to the last's end
        const std::vector<LegSpan> *pieces; ///< the pieces flown, in increasing y
        int a_lo = 0, a_hi = -1;            ///< the columns of a's x range (strip_columns)
        double area_sum = 0, area_n = 0, B = 0;
    };
    /// What one row of a candidate is: the piece over it, its band, which sums it feeds.
    struct RowLook {
        LegSpan on;
        bool on_leg = false, predict = false, eer = false, in_a = false;
        int band = 0;
    };
    /// One grid column of the cache.
    struct Column {
        bool ready = false; ///< filled, and its map tiles unchanged since
        ColumnTiles read;   ///< the map tiles it read
    };
    void fill_columns(const cov_grid_t *map, int c0, int c1);
    void fill_column(int32_t ix);
    /// The cache's rows of grid row iy: every row, the EER rows (iy % eer step
    /// == 0), the prediction rows (iy % eval_row_step == 0).
    size_t mean_row_of(int32_t iy) const { return static_cast<size_t>(iy - cache_r0_); }
    size_t eer_row_of(int32_t iy) const {
        return static_cast<size_t>(iy / cache_eer_step_ - cache_r0_ / cache_eer_step_);
    }
    size_t pred_row_of(int32_t iy) const {
        const int step = pred_step();
        return static_cast<size_t>(iy / step - cache_r0_ / step);
    }
    /// The prediction rows' and the EER rows' strides (rows).
    int pred_step() const { return cfg_.eval_row_step * row_stride_; }
    int eer_step() const { return pred_step() == 1 ? 1 : 2 * pred_step(); }
    /// The first row >= iy that a candidate reads.
    int32_t first_row_from(int32_t iy) const;
    void build_looks(bool north);
    void build_band(bool north, int band);
    void strip_columns(int c0, int c1, double x_from, double x_to, int *lo, int *hi) const;
    void scan_row(RowScan *s, int32_t iy) const;
    void add_strip(size_t row, int from, int to, double *sum, double *n) const;
    void swath_cells(RowScan *s, const RowLook &r, int32_t iy, int32_t f0, int32_t f1) const;
    bool map_cell(int32_t ix, int32_t iy, int32_t *mx, int32_t *my) const;
    PlanConfig cfg_;
    const cov_curve_t *curve_;
    const cov_workspace_t *ws_;
    LegGeometry legs_;
    DriftModel drift_;
    LookModelPtr lm_; ///< for the map's levels (rebuilt if they change)
    cov_levels_t levels_{};
    cov_grid_config_t real_{}; ///< the map's grid
    cov_grid_config_t geom_{}; ///< the survey grid (the map's at heading 0)
    int row_stride_ = 1;       ///< along-track sampling (the header's comment)
    RegionPtr region_;

    // look tables per direction (0 north, 1 south): [band][offset + R] -> K values
    struct Looks {
        int R = 0;
        int shift[DriftModel::kBands] = {}; ///< per band: drift offset in cells
        bool valid = false;
        std::vector<cov_q16_t> q;
        std::vector<double> d;
        std::vector<double> p; ///< [band][offset + R] -> K+1 bin weights (look_bin_weights)
        std::vector<uint8_t> nonzero;
    };
    Looks looks_[2];
    void swath_eer(const Looks &lk, int band, int shift, int32_t iy, int32_t f0, int32_t f1) const;
    mutable std::vector<double> eer_; ///< swath_eer's terms of the row being scanned

    // the column cache (begin_decision() at each decide/evaluate drops the stale columns)
    const cov_grid_t *cache_map_ = nullptr;
    int cache_r0_ = 0, cache_r1_ = -1, cache_eer_step_ = 1;
    std::vector<Column> columns_; ///< per grid column
    size_t columns_filled_ = 0;
    /// per cached row and column: the mean (NaN outside the workspace), on
    /// the EER rows the K+1 entropies, on the prediction rows the map cell's values
    ColumnBlocks cache_;
    std::vector<double> unseen_ent_; ///< the K+1 entropies of a never-seen cell
};

} // namespace cov

#endif // COV_COVPLAN_PASS_SCORER_HPP
