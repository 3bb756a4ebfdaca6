// pass_scorer.cpp - see pass_scorer.hpp.
#include "pass_scorer.hpp"

#include "cell_entropies.hpp"

#include <algorithm>
#include <cmath>

namespace cov {

PassScorer::PassScorer(const PlanConfig &cfg, const cov_curve_t *curve, const cov_workspace_t *ws,
                       const LegGeometry &legs)
    : cfg_(cfg), curve_(curve), ws_(ws), legs_(legs),
      drift_(legs, cfg.sigma0_m, cfg.sigma_growth, cov_curve_reach_m(curve)) {}

namespace {
/// The map's grid turned to the legs' heading: the smallest survey-frame box
/// of whole cells that holds it. At heading 0 the map's grid itself.
cov_grid_config_t survey_grid(const cov_grid_config_t &g, const LegGeometry &legs) {
    if (legs.frame().heading_rad == 0.0)
        return g;
    const double w = g.width_cells * g.cell_m, h = g.height_cells * g.cell_m;
    const double xs[4] = {0, w, w, 0}, ys[4] = {0, 0, h, h};
    double c0 = INFINITY, c1 = -INFINITY, s0 = INFINITY, s1 = -INFINITY;
    for (int i = 0; i < 4; i++) {
        double c = 0, s = 0;
        legs.from_local(g.origin_x_m + xs[i], g.origin_y_m + ys[i], &c, &s);
        c0 = std::min(c0, c);
        c1 = std::max(c1, c);
        s0 = std::min(s0, s);
        s1 = std::max(s1, s);
    }
    cov_grid_config_t v = g;
    v.origin_x_m = c0;
    v.origin_y_m = s0;
    v.width_cells = static_cast<int32_t>(std::ceil((c1 - c0) / g.cell_m - 1e-9));
    v.height_cells = static_cast<int32_t>(std::ceil((s1 - s0) / g.cell_m - 1e-9));
    return v;
}
} // namespace

bool PassScorer::map_cell(int32_t ix, int32_t iy, int32_t *mx, int32_t *my) const {
    if (legs_.frame().heading_rad == 0.0) {
        *mx = ix;
        *my = iy;
        return true; // the same grid
    }
    double x = 0, y = 0;
    legs_.to_local(geom_.origin_x_m + (ix + 0.5) * geom_.cell_m,
                   geom_.origin_y_m + (iy + 0.5) * geom_.cell_m, &x, &y);
    const double fx = std::floor((x - real_.origin_x_m) / real_.cell_m);
    const double fy = std::floor((y - real_.origin_y_m) / real_.cell_m);
    if (!(fx >= 0 && fx < real_.width_cells && fy >= 0 && fy < real_.height_cells))
        return false;
    *mx = static_cast<int32_t>(fx);
    *my = static_cast<int32_t>(fy);
    return true;
}

bool PassScorer::workspace_map_cell(int32_t ix, int32_t iy, int32_t *mx, int32_t *my) const {
    return region_ && map_cell(ix, iy, mx, my) && cov_region_contains_cell(region_.get(), *mx, *my);
}

bool PassScorer::survey_cell(const cov_grid_t *map, int32_t ix, int32_t iy,
                             const cov_q16_t **cell) const {
    int32_t mx = 0, my = 0;
    if (!workspace_map_cell(ix, iy, &mx, &my))
        return false;
    *cell = cov_grid_cell(map, mx, my);
    return true;
}

bool PassScorer::prepare(const cov_grid_t *map) {
    const cov_grid_config_t *g = cov_grid_config(map);
    const bool same =
        region_ && g->origin_x_m == real_.origin_x_m && g->origin_y_m == real_.origin_y_m &&
        g->cell_m == real_.cell_m && g->width_cells == real_.width_cells &&
        g->height_cells == real_.height_cells && cov_levels_equal(&g->levels, &levels_);
    if (same)
        return true;
    lm_.reset();
    region_.reset();
    real_ = *g;
    geom_ = survey_grid(*g, legs_);
    levels_ = g->levels;
    looks_[0].valid = looks_[1].valid = false;
    cache_map_ = nullptr; // the column cache is sized for the old geometry and levels
    const double leg_rows = std::ceil((legs_.north_end_m() - legs_.south_end_m()) / geom_.cell_m);
    row_stride_ = 1;
    if (cfg_.max_scan_rows > 0 && leg_rows > cfg_.max_scan_rows)
        row_stride_ = static_cast<int>(std::ceil(leg_rows / cfg_.max_scan_rows));
    cov_lookmodel_t *lm = nullptr;
    if (cov_lookmodel_create(curve_, &levels_, &lm) != COV_OK)
        return false;
    lm_.reset(lm);
    cov_region_t *region = nullptr;
    if (cov_region_create(&real_, ws_, &region) != COV_OK)
        return false;
    region_.reset(region);
    if (cov_region_cells(region_.get()) == 0) {
        region_.reset();
        return false;
    }
    return true;
}

int32_t PassScorer::first_row_from(int32_t iy) const {
    const int32_t r = iy % row_stride_;
    return r == 0 ? iy : iy + (r > 0 ? row_stride_ - r : -r);
}

void PassScorer::observe(const std::vector<cov_pose_sample_t> &smoothed, double offset_m,
                         bool north, const LegSpan &span) {
    drift_.observe(smoothed, offset_m, north, span);
    looks_[0].valid = looks_[1].valid = false;
}

namespace {
/// The weights of cov_eer_from_look's terms for a look of miss probabilities
/// miss[0..K-1]: p[0] = miss[0] (no detection above w_1), p[k + 1] =
/// miss[k + 1] - miss[k] (miss[K] = 1), or 0 where that is <= 0 (a bin
/// cov_eer_from_look skips).
void look_bin_weights(int K, const double *miss, double *p) {
    p[0] = miss[0];
    for (int k = 0; k < K; k++) {
        const double next = k + 1 < K ? miss[k + 1] : 1.0;
        const double pk = next - miss[k];
        p[k + 1] = pk <= 0.0 ? 0.0 : pk; // (a NaN stays NaN, as there)
    }
}
} // namespace

void PassScorer::build_band(bool north, int b) {
    Looks &lk = looks_[north ? 0 : 1];
    const int K = levels_.k;
    const int W = 2 * lk.R + 1;
    const double sigma = drift_.sigma_m(north, b);
    for (int o = -lk.R; o <= lk.R; o++) {
        // heading north: starboard is east, mu = x_cell - d; south: mu = d - x_cell
        const double mu = (north ? 1.0 : -1.0) * o * geom_.cell_m;
        const size_t at = (static_cast<size_t>(b) * W + static_cast<size_t>(o + lk.R));
        cov_look_miss_exact(lm_.get(), mu, sigma, &lk.d[at * K]);
        int nz = 0;
        for (int k = 0; k < K; k++) {
            lk.q[at * K + k] = cov_q16_from_miss(lk.d[at * K + k]);
            nz |= lk.q[at * K + k] != COV_Q16_ONE;
        }
        lk.nonzero[at] = static_cast<uint8_t>(nz);
        look_bin_weights(K, &lk.d[at * K], &lk.p[at * (K + 1)]);
    }
}

void PassScorer::build_looks(bool north) {
    Looks &lk = looks_[north ? 0 : 1];
    if (lk.valid)
        return;
    const int K = levels_.k;
    const int bands = DriftModel::kBands;
    double smax = 0, emax = 0;
    for (int b = 0; b < bands; b++) {
        smax = std::max(smax, drift_.sigma_m(north, b));
        const double e = drift_.offset_m(north, b);
        lk.shift[b] = static_cast<int>(std::lround(e / geom_.cell_m));
        emax = std::max(emax, std::fabs(e));
    }
    lk.R =
        static_cast<int>(std::ceil((cov_curve_reach_m(curve_) + 3.0 * smax + emax) / geom_.cell_m));
    const size_t W = static_cast<size_t>(2 * lk.R + 1);
    lk.q.assign(static_cast<size_t>(bands) * W * K, COV_Q16_ONE);
    lk.d.assign(static_cast<size_t>(bands) * W * K, 1.0);
    lk.nonzero.assign(static_cast<size_t>(bands) * W, 0);
    lk.p.assign(static_cast<size_t>(bands) * W * (K + 1), 0.0);
    for (int b = 0; b < bands; b++)
        build_band(north, b);
    lk.valid = true;
}

void PassScorer::begin_decision(const cov_grid_t *map) {
    const double cell = geom_.cell_m;
    // A column's values are a function of its map cells (and of the geometry
    // and levels, whose change resets cache_map_ in prepare()): it stays
    // filled while none of the tiles it read has a newer stamp. The reader
    // token says the stamps are this map's own (grid.h); without it, all go.
    const bool keep = map == cache_map_ && cov_grid_has_reader(map, this) &&
                      columns_.size() == static_cast<size_t>(geom_.width_cells);
    cache_map_ = map;
    cache_r0_ =
        std::max(0, static_cast<int>(std::floor((legs_.ymin_m() - geom_.origin_y_m) / cell)) - 1);
    cache_r1_ =
        std::min(geom_.height_cells - 1,
                 static_cast<int>(std::ceil((legs_.ymax_m() - geom_.origin_y_m) / cell)) + 1);
    cache_eer_step_ = eer_step();
    const size_t width = static_cast<size_t>(geom_.width_cells);
    const size_t rows = static_cast<size_t>(std::max(cache_r1_ - cache_r0_ + 1, 0));
    const size_t eer_rows =
        rows > 0
            ? static_cast<size_t>(cache_r1_ / cache_eer_step_ - cache_r0_ / cache_eer_step_ + 1)
            : 0;
    const int pstep = pred_step();
    ColumnBlocks::Dims dims;
    dims.mean_rows = rows;
    dims.pred_rows = rows > 0 ? static_cast<size_t>(cache_r1_ / pstep - cache_r0_ / pstep + 1) : 0;
    dims.eer_rows = eer_rows;
    dims.ent_per_cell = static_cast<size_t>(levels_.k + 1);
    dims.cell_values = static_cast<size_t>(levels_.k);
    // blocks are allocated as columns are filled; a column's values are written then
    const bool same_blocks = cache_.configure(
        geom_.width_cells, dims, static_cast<size_t>(cfg_.scorer_cache_mb * 1024.0 * 1024.0));
    if (keep && same_blocks) {
        for (Column &c : columns_)
            c.ready = c.ready && !c.read.changed(map);
    } else {
        columns_.assign(width, Column{});
        cov_grid_add_reader(map, this);
    }
    unseen_ent_.resize(static_cast<size_t>(levels_.k + 1));
    cell_entropies(levels_, nullptr, unseen_ent_.data());
}

void PassScorer::fill_column(int32_t ix) {
    const int K = levels_.k;
    const double ys = legs_.south_end_m(), ye = legs_.north_end_m();
    Column &col = columns_[static_cast<size_t>(ix)];
    col.read.begin(cache_map_);
    columns_filled_++;
    for (int32_t iy = first_row_from(cache_r0_); iy <= cache_r1_; iy += row_stride_) {
        double &mean = cache_.mean(ix, mean_row_of(iy));
        mean = std::nan("");
        const bool eer = iy % cache_eer_step_ == 0;
        double *e = eer ? cache_.ent(ix, eer_row_of(iy)) : nullptr;
        if (e)
            std::fill(e, e + K + 1, 0.0);
        int32_t mx = 0, my = 0;
        if (!workspace_map_cell(ix, iy, &mx, &my))
            continue;
        col.read.add(mx, my);
        const cov_q16_t *c = cov_grid_cell(cache_map_, mx, my);
        if (c && never_seen(c, K))
            c = nullptr;             // the same doubles as no tile: every level is COV_Q16_ONE
        if (iy % pred_step() == 0) { // the cell a prediction fuses a look into
            cov_q16_t *v = cache_.pred(ix, pred_row_of(iy));
            if (c)
                std::copy(c, c + K, v);
            else
                std::fill(v, v + K, COV_Q16_ONE); // fuse(ONE, q) = q: as no cell
        }
        mean = c ? cov_hist_mean(&levels_, c) : 0.5;
        const double y = geom_.origin_y_m + (iy + 0.5) * geom_.cell_m;
        if (!e || !(y >= ys && y < ye))
            continue;
        if (c)
            cell_entropies(levels_, c, e);
        else
            std::copy(unseen_ent_.begin(), unseen_ent_.end(), e);
    }
    col.read.end();
    col.ready = true;
}

namespace {
/// cov_eer_from_look on the cached entropies (ent[0]: no look in any bin,
/// ent[k + 1]: a look in bin k) and the look's bin weights (look_bin_weights),
/// the same operations in the same order: a bin it skips has weight 0, and
/// adding 0 * ent (finite, >= 0) to eh (>= +0) leaves eh as it is.
double eer_cached(int K, const double *ent, const double *p) {
    const double h0 = ent[0];
    double eh = p[0] * h0;
    for (int k = 0; k < K; k++)
        eh += p[k + 1] * ent[k + 1];
    const double eer = h0 - eh;
    return eer > 0.0 ? eer : 0.0;
}
} // namespace

bool PassScorer::score(const cov_grid_t *map, double d_m, bool north, double x_from, double x_to,
                       PassScore *out) {
    Strip a;
    a.x_from_m = x_from;
    a.x_to_m = x_to;
    return score(map, d_m, north, a, legs_.full_span(), out);
}

void PassScorer::fill_columns(const cov_grid_t *map, int c0, int c1) {
    if (cache_map_ != map || columns_.size() != static_cast<size_t>(geom_.width_cells))
        begin_decision(map);
    cache_.hold(c0, c1, [this](int from, int to) { // a dropped block's columns are empty
        for (int ix = from; ix <= to && ix < geom_.width_cells; ix++)
            columns_[static_cast<size_t>(ix)].ready = false;
    });
    for (int32_t ix = c0; ix <= c1; ix++)
        if (!columns_[static_cast<size_t>(ix)].ready)
            fill_column(ix); // each filled once, until its map tiles change
}

bool PassScorer::score(const cov_grid_t *map, double d_m, bool north, const Strip &a,
                       const LegSpan &span, PassScore *out) {
    return score(map, d_m, north, a, std::vector<LegSpan>{span}, out);
}

bool PassScorer::score(const cov_grid_t *map, double d_m, bool north, const Strip &a,
                       const std::vector<LegSpan> &pieces, PassScore *out) {
    if (pieces.empty())
        return false;
    const LegSpan span{pieces.front().y0_m, pieces.back().y1_m};
    if (!prepare(map))
        return false;
    build_looks(north);
    const int R = looks_[north ? 0 : 1].R;
    const double cell = geom_.cell_m;
    const int jd = static_cast<int>(std::floor((d_m - geom_.origin_x_m) / cell));
    if (jd < -R || jd >= geom_.width_cells + R)
        return false;
    // only the columns of the strip and of the swath, only the rows of the workspace
    auto col_of = [&](double x) {
        return static_cast<int>(std::floor((x - geom_.origin_x_m) / cell));
    };
    const int c0 =
        std::max(0, std::min(jd - R, std::isfinite(a.x_from_m) ? col_of(a.x_from_m)
                                                               : col_of(legs_.xmin_m())) -
                        1);
    const int c1 = std::min(
        geom_.width_cells - 1,
        std::max(jd + R, std::isfinite(a.x_to_m) ? col_of(a.x_to_m) : col_of(legs_.xmax_m())) + 1);
    fill_columns(map, c0, c1);
    RowScan s{map, north, jd, c0, c1, a, span, &pieces};
    strip_columns(c0, c1, a.x_from_m, a.x_to_m, &s.a_lo, &s.a_hi);
    // rows neither on the leg nor in the strip add nothing: a partial leg scans fewer
    auto row_of = [&](double y, int fallback) {
        return std::isfinite(y) ? static_cast<int>(std::floor((y - geom_.origin_y_m) / cell))
                                : fallback;
    };
    const int r_lo =
        std::max(cache_r0_, std::min(row_of(span.y0_m, cache_r0_), row_of(a.y_from_m, cache_r0_)));
    const int r_hi =
        std::min(cache_r1_, std::max(row_of(span.y1_m, cache_r1_), row_of(a.y_to_m, cache_r1_)));
    for (int32_t iy = first_row_from(r_lo); iy <= r_hi; iy += row_stride_)
        scan_row(&s, iy);
    out->benefit_bits = s.B;
    out->area_cells = s.area_n;
    out->area_mean = s.area_n > 0 ? s.area_sum / s.area_n : 1.0;
    return true;
}

bool PassScorer::low_rows(const cov_grid_t *map, double x_lo, double x_hi, double below,
                          double *y_lo, double *y_hi) {
    if (!prepare(map))
        return false;
    const double cell = geom_.cell_m;
    const int c0 = std::max(0, static_cast<int>(std::ceil((x_lo - geom_.origin_x_m) / cell - 0.5)));
    const int c1 = std::min(geom_.width_cells - 1,
                            static_cast<int>(std::floor((x_hi - geom_.origin_x_m) / cell - 0.5)));
    if (c0 > c1)
        return false;
    fill_columns(map, c0, c1);
    int first = -1, last = -1;
    for (int32_t iy = first_row_from(cache_r0_); iy <= cache_r1_; iy += row_stride_) {
        double sum = 0, n = 0;
        for (int32_t ix = c0; ix <= c1; ix++) {
            const double m = cache_.mean(ix, mean_row_of(iy));
            if (!std::isnan(m)) {
                sum += m;
                n += 1;
            }
        }
        if (n > 0 && sum / n < below) {
            first = first < 0 ? iy : first;
            last = iy;
        }
    }
    if (first < 0)
        return false;
    // the rows between the sampled ones may be low too: their extent
    *y_lo = geom_.origin_y_m + std::max(first - row_stride_ + 1, cache_r0_) * cell;
    *y_hi = geom_.origin_y_m + std::min(last + row_stride_, cache_r1_ + 1) * cell;
    return true;
}

// The columns in [c0, c1] whose cell centres x = origin + (ix + 0.5) cell (as
// scan_row computes them) satisfy x_from < x <= x_to, as [*lo, *hi] (empty:
// *lo > *hi). x is nondecreasing in ix, so both tests flip once: bisection.
void PassScorer::strip_columns(int c0, int c1, double x_from, double x_to, int *lo, int *hi) const {
    auto x_of = [&](int ix) { return geom_.origin_x_m + (ix + 0.5) * geom_.cell_m; };
    int l = c0, h = c1 + 1; // the first ix with x > x_from
    while (l < h) {
        const int m = l + (h - l) / 2;
        if (x_of(m) > x_from)
            h = m;
        else
            l = m + 1;
    }
    *lo = l;
    h = c1 + 1; // the first ix with x > x_to
    while (l < h) {
        const int m = l + (h - l) / 2;
        if (x_of(m) <= x_to)
            l = m + 1;
        else
            h = m;
    }
    *hi = l - 1;
}

// The strip's cells [from, to] of cache row `row` that no look reaches: their mean as it is.
void PassScorer::add_strip(size_t row, int from, int to, double *sum, double *n) const {
    double s = *sum, c = *n; // locals: the cache could alias the sums
    ColumnBlocks::pieces(from, to, [&](int a, int b) {
        const double *mean = cache_.mean_row(a, row);
        const int base = ColumnBlocks::block_start(a);
        for (int ix = a; ix <= b; ix++) {
            const double now = mean[ix - base];
            if (!std::isnan(now)) { // NaN: outside the workspace
                s += now;
                c += 1;
            }
        }
    });
    *sum = s;
    *n = c;
}

// A row's cells in increasing ix, so the sums take the same doubles in the
// same order as one loop over [c0, c1] testing each cell: the strip's cells
// left of the swath, the swath's cells, the strip's cells right of it.
void PassScorer::scan_row(RowScan *s, int32_t iy) const {
    const Looks &lk = looks_[s->north ? 0 : 1];
    const double y = geom_.origin_y_m + (iy + 0.5) * geom_.cell_m;
    RowLook r{};
    r.on = s->span; // the piece flown over this row, if any
    for (const LegSpan &p : *s->pieces)
        if (y >= p.y0_m && y < p.y1_m) {
            r.on = p;
            r.on_leg = true;
            break;
        }
    r.band = drift_.band_at(s->north ? y - r.on.y0_m : r.on.y1_m - y);
    r.predict = r.on_leg && iy % pred_step() == 0;
    r.eer = r.on_leg && iy % eer_step() == 0;
    r.in_a = y >= s->a.y_from_m && y < s->a.y_to_m;
    if (!r.in_a && !r.eer)
        return; // no cell of the row adds anything
    const size_t row = mean_row_of(iy);
    if (!r.predict && !r.eer) { // 3 rows in 4: the strip's means as they are, in one loop
        add_strip(row, std::max(s->c0, s->a_lo), std::min(s->c1, s->a_hi), &s->area_sum,
                  &s->area_n);
        return;
    }
    const int shift = s->jd + lk.shift[r.band];
    const int f0 = r.on_leg ? std::max(s->c0, shift - lk.R) : s->c1 + 1;
    const int f1 = r.on_leg ? std::min(s->c1, shift + lk.R) : s->c1;
    if (r.in_a)
        add_strip(row, std::max(s->c0, s->a_lo), std::min(f0 - 1, s->a_hi), &s->area_sum,
                  &s->area_n);
    if (r.eer && f0 <= f1)
        swath_eer(lk, r.band, shift, iy, f0, f1);
    swath_cells(s, r, iy, f0, f1);
    if (r.in_a)
        add_strip(row, std::max(f1 + 1, s->a_lo), std::min(s->c1, s->a_hi), &s->area_sum,
                  &s->area_n);
}

// The EER term of every swath cell of an EER row, [f0, f1], before any is
// added: the cells' sums do not depend on each other, so the processor works
// on several at once (they are added to B in order, by swath_cell).
void PassScorer::swath_eer(const Looks &lk, int band, int shift, int32_t iy, int32_t f0,
                           int32_t f1) const {
    const int K = levels_.k, R = lk.R, W = 2 * R + 1;
    const double weight = eer_step(); // the EER rows stand for the rows between them
    eer_.resize(static_cast<size_t>(W));
    const size_t row = eer_row_of(iy);
    ColumnBlocks::pieces(f0, f1, [&](int a, int b) {
        const double *ent = cache_.ent(a, row); // cell ix's K+1 values at (ix - a) (K + 1)
        for (int32_t ix = a; ix <= b; ix++) {
            const size_t at = static_cast<size_t>(band) * W + static_cast<size_t>(ix - shift + R);
            eer_[static_cast<size_t>(ix - f0)] =
                eer_cached(K, ent + static_cast<size_t>(ix - a) * (K + 1), &lk.p[at * (K + 1)]) *
                weight;
        }
    });
}

// The swath's cells [f0, f1] of a row (within R of its drift-shifted
// offset), in increasing ix; eer_[ix - f0]: a cell's EER term (swath_eer).
void PassScorer::swath_cells(RowScan *s, const RowLook &r, int32_t iy, int32_t f0,
                             int32_t f1) const {
    const Looks &lk = looks_[s->north ? 0 : 1];
    const int K = levels_.k, R = lk.R, W = 2 * R + 1;
    const int step = cfg_.eval_row_step; // a prediction row stands for this many strip rows
    const int shift = s->jd + lk.shift[r.band];
    const uint8_t *nonzero = &lk.nonzero[static_cast<size_t>(r.band) * W];
    const size_t row = mean_row_of(iy), prow = r.predict ? pred_row_of(iy) : 0;
    double area_sum = s->area_sum, area_n = s->area_n, B = s->B; // locals: no aliasing
    ColumnBlocks::pieces(f0, f1, [&](int from, int to) {
        const int base = ColumnBlocks::block_start(from);
        const double *mean = cache_.mean_row(from, row);

        for (int32_t ix = from; ix <= to; ix++) {
            const double now = mean[ix - base];
            const bool in_a = r.in_a && ix >= s->a_lo && ix <= s->a_hi;
            if ((!in_a && !r.eer) || std::isnan(now))
                continue; // nothing to add, or outside the workspace
            if (in_a) {
                area_sum += now;
                area_n += 1;
            }
            const int o = ix - shift;
            if (!nonzero[o + R])
                continue;
            if (in_a && r.predict) {
                const size_t at = static_cast<size_t>(r.band) * W + static_cast<size_t>(o + R);
                const cov_q16_t *c = cache_.pred(ix, prow); // a workspace cell: cached
                const cov_q16_t *q = &lk.q[at * K];
                cov_q16_t fused[COV_K_MAX];
                for (int k = 0; k < K; k++)
                    fused[k] = cov_q16_fuse(c[k], q[k]);
                area_sum += (cov_hist_mean(&levels_, fused) - now) * step;
            }
            if (r.eer)
                B += eer_[static_cast<size_t>(ix - f0)];
        }
    });
    s->area_sum = area_sum;
    s->area_n = area_n;
    s->B = B;
}

} // namespace cov
