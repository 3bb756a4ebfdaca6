// gap_columns.cpp - see gap_columns.hpp.
#include "gap_columns.hpp"

namespace cov {

namespace {
bool same_grid(const cov_grid_config_t &a, const cov_grid_config_t &b) {
    return a.origin_x_m == b.origin_x_m && a.origin_y_m == b.origin_y_m && a.cell_m == b.cell_m &&
           a.width_cells == b.width_cells && a.height_cells == b.height_cells &&
           cov_levels_equal(&a.levels, &b.levels);
}
} // namespace

void GapColumns::begin(const cov_grid_t *map, const PassScorer &sc, int row_step) {
    const bool keep = map == map_ && cov_grid_has_reader(map, this) && row_step == row_step_ &&
                      same_grid(sc.grid(), geom_) &&
                      cols_.size() == static_cast<size_t>(geom_.width_cells);
    if (keep) {
        for (Column &c : cols_)
            c.ready = c.ready && !c.read.changed(map);
        return;
    }
    map_ = map;
    geom_ = sc.grid();
    row_step_ = row_step;
    cols_.assign(static_cast<size_t>(geom_.width_cells), Column{});
    cov_grid_add_reader(map, this);
}

void GapColumns::sum_column(const PassScorer &sc, int32_t ix) {
    Column &col = cols_[static_cast<size_t>(ix)];
    col.read.begin(map_);
    col.sum = col.cnt = 0;
    for (int32_t iy = 0; iy < geom_.height_cells; iy += row_step_) {
        int32_t mx = 0, my = 0;
        if (!sc.workspace_map_cell(ix, iy, &mx, &my))
            continue;
        col.read.add(mx, my);
        const cov_q16_t *c = cov_grid_cell(map_, mx, my);
        col.sum += c ? cov_hist_mean(&sc.levels(), c) : 0.5;
        col.cnt += 1;
    }
    col.read.end();
    col.ready = true;
    summed_++;
}

void GapColumns::sums(const cov_grid_t *map, const PassScorer &sc, int row_step,
                      const std::vector<int32_t> &cols, std::vector<double> *sum,
                      std::vector<double> *cnt) {
    begin(map, sc, row_step);
    sum->assign(static_cast<size_t>(geom_.width_cells), 0.0);
    cnt->assign(static_cast<size_t>(geom_.width_cells), 0.0);
    for (int32_t ix : cols) {
        Column &c = cols_[static_cast<size_t>(ix)];
        if (!c.ready)
            sum_column(sc, ix);
        (*sum)[static_cast<size_t>(ix)] = c.sum;
        (*cnt)[static_cast<size_t>(ix)] = c.cnt;
    }
}

} // namespace cov
