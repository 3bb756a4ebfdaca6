// layers.cpp - see layers.hpp.
#include "layers.hpp"

#include <cmath>
#include <limits>

extern "C" {
#include "libcov/hist.h"
}

namespace cov::gis {

CoverageLayers coverage_layers(const cov_grid_t *g, const cov_region_t *region,
                               const cov_objective_t &obj) {
    const cov_grid_config_t *cfg = cov_grid_config(g);
    CoverageLayers L;
    L.cols = cfg->width_cells;
    L.rows = cfg->height_cells;
    L.cell_m = cfg->cell_m;
    L.x0_m = cfg->origin_x_m;
    L.y0_m = cfg->origin_y_m;
    L.w_thresh = obj.w_thresh;
    L.p2 = obj.p2;
    const size_t n = (size_t)L.cols * (size_t)L.rows;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    L.mean.assign(n, nan);
    L.p_ge.assign(n, nan);
    L.fail16.assign(n, nan);
    for (int iy = 0; iy < L.rows; ++iy) {
        const int row = L.rows - 1 - iy;
        for (int ix = 0; ix < L.cols; ++ix) {
            if (region && !cov_region_contains_cell(region, ix, iy))
                continue;
            const cov_q16_t *c = cov_grid_cell(g, ix, iy);
            // An unallocated tile is "nothing seen", as in criteria.h.
            const double mean = c ? cov_hist_mean(&cfg->levels, c) : 0.5;
            const double p = c ? cov_hist_p_ge(&cfg->levels, c, obj.w_thresh) : 0.0;
            const bool meets = obj.p2 <= 0.0 || (mean - 0.5 > 0.0 && p >= obj.p2);
            const size_t i = L.index(ix, row);
            L.mean[i] = cov_float_at_or_below(mean);
            L.p_ge[i] = cov_float_at_or_below(p);
            L.fail16[i] = meets ? 0.0f : 1.0f;
            L.workspace_cells++;
            L.failing_cells += meets ? 0 : 1;
        }
    }
    return L;
}

} // namespace cov::gis
