// layers.hpp - the per-cell fields a GIS export carries (no I/O).
//
// Values are the map's conservative bounds (hist.h), computed by the same
// libcov functions covrender's cell_mean / cell_p_ge call (cov_hist_mean,
// cov_hist_p_ge), and stored as float32 rounded DOWN (toward less coverage):
// a float never exceeds the double bound it stands for. covrender rounds to
// nearest; the two differ by at most one float ulp (6e-8 near 1).
//
// The criterion-16 mask repeats criteria.c's per-cell test exactly (a cell
// meets P2 iff it was seen, E[W] - 0.5 > 0, and P(W >= w_thresh) >= p2, in
// double precision; p2 <= 0 passes every cell), so the number of failing
// cells is N (1 - frac16) of cov_criteria_eval, cell for cell.
#pragma once

#include <cstddef>
#include <vector>

extern "C" {
#include "libcov/criteria.h"
#include "libcov/grid.h"
#include "libcov/polygon.h"
}

namespace cov::gis {

/// One float per cell in IMAGE order: row 0 is the NORTH edge of the grid
/// (grid row iy = height - 1 - row), column = grid column ix. Cells outside
/// the workspace hold NaN (the rasters' nodata) in every field.
struct CoverageLayers {
    int cols = 0, rows = 0;
    double cell_m = 0.0;
    double x0_m = 0.0, y0_m = 0.0; ///< south-west corner of the grid, local frame (m)
    std::vector<float> mean;       ///< E[W] lower bound, 0.5..1
    std::vector<float> p_ge;       ///< P(W >= w_thresh) lower bound, 0..1
    std::vector<float> fail16;     ///< 1: fails criterion (16), 0: passes
    size_t workspace_cells = 0;    ///< cells not NaN
    size_t failing_cells = 0;      ///< cells with fail16 == 1
    double w_thresh = 0.0, p2 = 0.0;
    size_t index(int col, int row) const { return (size_t)row * (size_t)cols + (size_t)col; }
};

/// Fields of grid g over region (NULL: every cell is in the workspace), with
/// obj's w_thresh and p2. Cannot fail for a valid grid and objective.
CoverageLayers coverage_layers(const cov_grid_t *g, const cov_region_t *region,
                               const cov_objective_t &obj);

} // namespace cov::gis
