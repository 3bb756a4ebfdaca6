// pass_scorer.cpp - see pass_scorer.hpp.
#include "pass_scorer.hpp"

#include <algorithm>
#include <cmath>

namespace cov {

PassScorer::PassScorer(const PlanConfig &cfg, const cov_curve_t *curve, const cov_workspace_t *ws,
                       const LegGeometry &legs)
    : cfg_(cfg), curve_(curve), ws_(ws), legs_(legs),
      drift_(legs, cfg.sigma0_m, cfg.sigma_growth, cov_curve_reach_m(curve)) {}

bool PassScorer::prepare(const cov_grid_t *map) {
    const cov_grid_config_t *g = cov_grid_config(map);
    const bool same =
        region_ && g->origin_x_m == geom_.origin_x_m && g->origin_y_m == geom_.origin_y_m &&
        g->cell_m == geom_.cell_m && g->width_cells == geom_.width_cells &&
        g->height_cells == geom_.height_cells && cov_levels_equal(&g->levels, &levels_);
    if (same)
        return true;
    lm_.reset();
    region_.reset();
    geom_ = *g;
    levels_ = g->levels;
    looks_valid_ = false;
    cov_lookmodel_t *lm = nullptr;
    if (cov_lookmodel_create(curve_, &levels_, &lm) != COV_OK)
        return false;
    lm_.reset(lm);
    cov_region_t *region = nullptr;
    if (cov_region_create(&geom_, ws_, &region) != COV_OK)
        return false;
    region_.reset(region);
    if (cov_region_cells(region_.get()) == 0) {
        region_.reset();
        return false;
    }
    return true;
}

void PassScorer::observe(const std::vector<cov_pose_sample_t> &smoothed, double offset_m,
                         bool north) {
    drift_.observe(smoothed, offset_m, north);
    looks_valid_ = false;
}

void PassScorer::build_band(bool north, int b) {
    const int K = levels_.k;
    const int W = 2 * R_ + 1;
    const double sigma = drift_.sigma_m(north, b);
    for (int o = -R_; o <= R_; o++) {
        // heading north: starboard is east, mu = x_cell - d; south: mu = d - x_cell
        const double mu = (north ? 1.0 : -1.0) * o * geom_.cell_m;
        const size_t at = (static_cast<size_t>(b) * W + static_cast<size_t>(o + R_));
        cov_look_miss_exact(lm_.get(), mu, sigma, &look_d_[at * K]);
        int nz = 0;
        for (int k = 0; k < K; k++) {
            look_q_[at * K + k] = cov_q16_from_miss(look_d_[at * K + k]);
            nz |= look_q_[at * K + k] != COV_Q16_ONE;
        }
        look_nonzero_[at] = static_cast<uint8_t>(nz);
    }
}

void PassScorer::build_looks(bool north) {
    if (looks_valid_ && looks_north_ == north)
        return;
    const int K = levels_.k;
    const int bands = DriftModel::kBands;
    double smax = 0, emax = 0;
    for (int b = 0; b < bands; b++) {
        smax = std::max(smax, drift_.sigma_m(north, b));
        const double e = drift_.offset_m(north, b);
        shift_[north ? 0 : 1][b] = static_cast<int>(std::lround(e / geom_.cell_m));
        emax = std::max(emax, std::fabs(e));
    }
    R_ =
        static_cast<int>(std::ceil((cov_curve_reach_m(curve_) + 3.0 * smax + emax) / geom_.cell_m));
    const size_t W = static_cast<size_t>(2 * R_ + 1);
    look_q_.assign(static_cast<size_t>(bands) * W * K, COV_Q16_ONE);
    look_d_.assign(static_cast<size_t>(bands) * W * K, 1.0);
    look_nonzero_.assign(static_cast<size_t>(bands) * W, 0);
    for (int b = 0; b < bands; b++)
        build_band(north, b);
    looks_north_ = north;
    looks_valid_ = true;
}

void PassScorer::begin_decision(const cov_grid_t *map) {
    const double cell = geom_.cell_m;
    cache_map_ = map;
    cache_r0_ =
        std::max(0, static_cast<int>(std::floor((legs_.ymin_m() - geom_.origin_y_m) / cell)) - 1);
    cache_r1_ =
        std::min(geom_.height_cells - 1,
                 static_cast<int>(std::ceil((legs_.ymax_m() - geom_.origin_y_m) / cell)) + 1);
    const int step = cfg_.eval_row_step;
    cache_eer_step_ = step == 1 ? 1 : 2 * step;
    columns_.resize(static_cast<size_t>(geom_.width_cells));
    for (Column &c : columns_)
        c.ready = false;
}

const PassScorer::Column &PassScorer::column(int32_t ix) {
    Column &col = columns_[static_cast<size_t>(ix)];
    if (col.ready)
        return col;
    const int K = levels_.k;
    const double ys = legs_.south_end_m(), ye = legs_.north_end_m();
    const int rows = cache_r1_ - cache_r0_ + 1;
    col.mean.assign(static_cast<size_t>(std::max(rows, 0)), std::nan(""));
    const int eer_rows =
        rows > 0 ? cache_r1_ / cache_eer_step_ - cache_r0_ / cache_eer_step_ + 1 : 0;
    col.ent.assign(static_cast<size_t>(eer_rows) * static_cast<size_t>(K + 1), 0.0);
    for (int32_t iy = cache_r0_; iy <= cache_r1_; iy++) {
        if (!cov_region_contains_cell(region_.get(), ix, iy))
            continue;
        const cov_q16_t *c = cov_grid_cell(cache_map_, ix, iy);
        col.mean[static_cast<size_t>(iy - cache_r0_)] = c ? cov_hist_mean(&levels_, c) : 0.5;
        const double y = geom_.origin_y_m + (iy + 0.5) * geom_.cell_m;
        if (iy % cache_eer_step_ != 0 || !(y >= ys && y < ye))
            continue;
        double *e =
            &col.ent[static_cast<size_t>(iy / cache_eer_step_ - cache_r0_ / cache_eer_step_) *
                     static_cast<size_t>(K + 1)];
        for (int k = -1; k < K; k++)
            e[k + 1] = cov_entropy_bits(cov_hist_mean_max(&levels_, c, k));
    }
    col.ready = true;
    return col;
}

namespace {
/// cov_eer_from_look on the cached entropies (ent[0]: no look in any bin,
/// ent[k + 1]: a look in bin k), the same operations in the same order.
double eer_cached(int K, const double *ent, const double *miss) {
    const double h0 = ent[0];
    double eh = miss[0] * h0;
    for (int k = 0; k < K; k++) {
        const double next = k + 1 < K ? miss[k + 1] : 1.0;
        const double pk = next - miss[k];
        if (pk <= 0.0)
            continue;
        eh += pk * ent[k + 1];
    }
    const double eer = h0 - eh;
    return eer > 0.0 ? eer : 0.0;
}
} // namespace

bool PassScorer::score(const cov_grid_t *map, double d_m, bool north, double x_from, double x_to,
                       PassScore *out) {
    if (!prepare(map))
        return false;
    build_looks(north);
    const double cell = geom_.cell_m;
    const int jd = static_cast<int>(std::floor((d_m - geom_.origin_x_m) / cell));
    if (jd < -R_ || jd >= geom_.width_cells + R_)
        return false;
    // only the columns of the strip and of the swath, only the rows of the workspace
    auto col_of = [&](double x) {
        return static_cast<int>(std::floor((x - geom_.origin_x_m) / cell));
    };
    const int c0 = std::max(
        0, std::min(jd - R_, std::isfinite(x_from) ? col_of(x_from) : col_of(legs_.xmin_m())) - 1);
    const int c1 = std::min(geom_.width_cells - 1, std::max(jd + R_, col_of(x_to)) + 1);
    if (cache_map_ != map || columns_.size() != static_cast<size_t>(geom_.width_cells))
        begin_decision(map);
    for (int32_t ix = c0; ix <= c1; ix++)
        column(ix); // each filled once per decision
    RowScan s{map, north, jd, c0, c1, x_from, x_to};
    for (int32_t iy = cache_r0_; iy <= cache_r1_; iy++)
        scan_row(&s, iy);
    out->benefit_bits = s.B;
    out->area_cells = s.area_n;
    out->area_mean = s.area_n > 0 ? s.area_sum / s.area_n : 1.0;
    return true;
}

void PassScorer::scan_row(RowScan *s, int32_t iy) const {
    const int K = levels_.k, W = 2 * R_ + 1, r0 = cache_r0_;
    const int step = cfg_.eval_row_step, eer_step = step == 1 ? 1 : 2 * step;
    const double cell = geom_.cell_m, L = legs_.length_m();
    const double ys = legs_.south_end_m(), ye = legs_.north_end_m();
    const double y = geom_.origin_y_m + (iy + 0.5) * cell;
    const bool on_leg = y >= ys && y < ye;
    const double along = s->north ? y - ys : ye - y;
    const int band = std::min(std::max(static_cast<int>(along / L * DriftModel::kBands), 0),
                              DriftModel::kBands - 1);
    const bool predict_row = on_leg && iy % step == 0;
    const bool eer_row = on_leg && iy % eer_step == 0;
    const size_t mrow = static_cast<size_t>(iy - r0);
    const size_t erow = static_cast<size_t>(iy / cache_eer_step_ - r0 / cache_eer_step_) *
                        static_cast<size_t>(K + 1);
    cov_q16_t fused[COV_K_MAX];
    for (int32_t ix = s->c0; ix <= s->c1; ix++) {
        const double x = geom_.origin_x_m + (ix + 0.5) * cell;
        const bool in_a = x <= s->x_to && x > s->x_from;
        const int o = ix - s->jd - shift_[s->north ? 0 : 1][band];
        const bool affected = on_leg && o >= -R_ && o <= R_;
        if (!in_a && !(affected && eer_row))
            continue;
        const Column &col = columns_[static_cast<size_t>(ix)];
        const double now = col.mean[mrow];
        if (std::isnan(now))
            continue; // outside the workspace
        if (in_a) {
            s->area_sum += now;
            s->area_n += 1;
        }
        if (!affected)
            continue;
        const size_t at = static_cast<size_t>(band) * W + static_cast<size_t>(o + R_);
        if (!look_nonzero_[at])
            continue;
        if (in_a && predict_row) {
            const cov_q16_t *c = cov_grid_cell(s->map, ix, iy);
            const cov_q16_t *lk = &look_q_[at * K];
            for (int k = 0; k < K; k++)
                fused[k] = c ? cov_q16_fuse(c[k], lk[k]) : lk[k];
            s->area_sum += (cov_hist_mean(&levels_, fused) - now) * step;
        }
        if (eer_row)
            s->B += eer_cached(K, &col.ent[erow], &look_d_[at * K]) * eer_step;
    }
}

} // namespace cov
