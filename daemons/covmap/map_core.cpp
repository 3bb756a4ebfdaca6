// map_core.cpp - see map_core.hpp.
#include "map_core.hpp"

#include "cov/wire/tile_codec.hpp"

#include "cov/common/samples.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace cov {
namespace {

constexpr double kDeg = kPi / 180.0;

bool finite_all(std::initializer_list<double> v) {
    for (double d : v)
        if (!std::isfinite(d))
            return false;
    return true;
}

// 2x2 row-major covariance [xx, xy, yx, yy]: finite, symmetric, PSD.
bool cov2_ok(const double c[4], double max_std_m) {
    if (!finite_all({c[0], c[1], c[2], c[3]}))
        return false;
    const double scale = std::fabs(c[0]) + std::fabs(c[3]) + 1e-12;
    if (std::fabs(c[1] - c[2]) > 1e-6 * scale)
        return false;
    if (c[0] < 0 || c[3] < 0)
        return false;
    if (c[0] * c[3] - c[1] * c[2] < -1e-9 * c[0] * c[3] - 1e-18)
        return false;
    return c[0] <= max_std_m * max_std_m && c[3] <= max_std_m * max_std_m;
}

cov_pose_sample_t interp(const cov_pose_sample_t &a, const cov_pose_sample_t &b, int64_t t) {
    if (b.utime == a.utime)
        return a;
    const double f = static_cast<double>(t - a.utime) / static_cast<double>(b.utime - a.utime);
    cov_pose_sample_t s;
    s.utime = t;
    s.x_m = a.x_m + f * (b.x_m - a.x_m);
    s.y_m = a.y_m + f * (b.y_m - a.y_m);
    s.heading_rad = a.heading_rad + f * wrap_pi(b.heading_rad - a.heading_rad);
    s.cov_xx_m2 = a.cov_xx_m2 + f * (b.cov_xx_m2 - a.cov_xx_m2);
    s.cov_xy_m2 = a.cov_xy_m2 + f * (b.cov_xy_m2 - a.cov_xy_m2);
    s.cov_yy_m2 = a.cov_yy_m2 + f * (b.cov_yy_m2 - a.cov_yy_m2);
    return s;
}

// Pose of a time-ordered trajectory at time t (t within its span).
cov_pose_sample_t at_time(const std::vector<cov_pose_sample_t> &tr, int64_t t) {
    auto it = std::lower_bound(tr.begin(), tr.end(), t,
                               [](const cov_pose_sample_t &s, int64_t v) { return s.utime < v; });
    if (it == tr.begin())
        return tr.front();
    if (it == tr.end())
        return tr.back();
    if (it->utime == t)
        return *it;
    return interp(*(it - 1), *it, t);
}

} // namespace

MapCore::MapCore(const MapConfig &cfg) : cfg_(cfg), suffix_exact_(cfg.straight_tol_deg <= 75.0) {}

MapCore::~MapCore() {
    cov_grid_destroy(base_);
    cov_grid_destroy(live_);
    cov_grid_destroy(pub_);
    cov_region_destroy(region_);
    cov_workspace_destroy(workspace_);
    for (auto &kv : models_)
        cov_lookmodel_destroy(kv.second);
    for (auto &kv : curves_)
        cov_curve_destroy(kv.second);
}

std::unique_ptr<MapCore> MapCore::create(const MapConfig &cfg, const CurveSet &extra_curves,
                                         std::string *err) {
    auto fail = [&](const std::string &why) {
        if (err)
            *err = why;
        return std::unique_ptr<MapCore>();
    };
    if (!(cfg.cell_m > 0) || !std::isfinite(cfg.cell_m))
        return fail("[map] cell_m must be > 0");
    if (!(cfg.width_m >= cfg.cell_m) || !(cfg.height_m >= cfg.cell_m) ||
        !std::isfinite(cfg.width_m) || !std::isfinite(cfg.height_m))
        return fail("[map] width_m and height_m must be at least one cell");
    if (cov_objective_check(&cfg.objective) != COV_OK)
        return fail("[map] objective out of range (w_thresh in (0.5,1], p1/p2 in [0,1], w_avg in "
                    "[0.5,1])");
    if (!(cfg.publish_period_s > 0))
        return fail("[map] publish_period_s must be > 0");
    std::unique_ptr<MapCore> c(new MapCore(cfg));
    for (const char *const *n = cov_curve_preset_names(); *n; ++n) {
        cov_curve_t *cv = nullptr;
        if (cov_curve_preset(*n, &cv) != COV_OK)
            return fail("cannot create preset curves");
        c->curves_[*n] = cv;
    }
    for (const auto &kv : extra_curves) {
        cov_curve_t *cv = nullptr;
        if (!kv.second || cov_curve_clone(kv.second, &cv) != COV_OK)
            return fail("curve '" + kv.first + "' is invalid");
        auto old = c->curves_.find(kv.first);
        if (old != c->curves_.end())
            cov_curve_destroy(old->second);
        c->curves_[kv.first] = cv;
    }
    if (!c->curves_.count(cfg.default_curve))
        return fail("[map] default_curve '" + cfg.default_curve + "' is not a known curve");
    // Levels: mission thresholds and every curve's plateau placed exactly.
    std::vector<double> must{cfg.objective.w_thresh, cfg.objective.w_avg};
    for (const auto &kv : c->curves_)
        must.push_back(cov_curve_peak(kv.second));
    if (cov_levels_default(cfg.bins, must.data(), must.size(), &c->levels_) != COV_OK)
        return fail("[map] bins must be in " + std::to_string(COV_K_MIN) + ".." +
                    std::to_string(COV_K_MAX));
    cov_grid_config_t gc{};
    gc.origin_x_m = cfg.origin_x_m;
    gc.origin_y_m = cfg.origin_y_m;
    gc.cell_m = cfg.cell_m;
    if (cfg.width_m / cfg.cell_m > COV_GRID_MAX_CELLS_PER_SIDE ||
        cfg.height_m / cfg.cell_m > COV_GRID_MAX_CELLS_PER_SIDE)
        return fail("[map] width_m or height_m is more than " +
                    std::to_string(COV_GRID_MAX_CELLS_PER_SIDE) + " cells of cell_m");
    gc.width_cells = static_cast<int32_t>(std::ceil(cfg.width_m / cfg.cell_m - 1e-9));
    gc.height_cells = static_cast<int32_t>(std::ceil(cfg.height_m / cfg.cell_m - 1e-9));
    gc.levels = c->levels_;
    if (map_tiles(gc.width_cells, gc.height_cells) > kMaxMapTiles)
        return fail("[map] width_m x height_m = " + std::to_string(cfg.width_m) + " m x " +
                    std::to_string(cfg.height_m) + " m at cell_m " + std::to_string(cfg.cell_m) +
                    " m is " + std::to_string(map_tiles(gc.width_cells, gc.height_cells)) +
                    " tiles of 32 x 32 cells; at most " + std::to_string(kMaxMapTiles));
    if (cov_grid_create(&gc, &c->base_) != COV_OK || cov_grid_create(&gc, &c->live_) != COV_OK ||
        cov_grid_create(&gc, &c->pub_) != COV_OK)
        return fail("[map] grid geometry invalid or too large");
    {
        const size_t n = static_cast<size_t>(cov_grid_tiles_x(c->live_)) *
                         static_cast<size_t>(cov_grid_tiles_y(c->live_));
        c->version_.assign(n, 0);
        c->requested_.assign(n, 0);
        c->undo_mark_.assign(n, 0);
        c->ones_.assign(static_cast<size_t>(COV_TILE_CELLS) * static_cast<size_t>(gc.levels.k),
                        COV_Q16_ONE);
    }
    std::vector<double> ws = cfg.workspace_xy_m;
    if (ws.empty()) {
        const double x0 = cfg.origin_x_m, y0 = cfg.origin_y_m;
        const double x1 = x0 + gc.width_cells * cfg.cell_m, y1 = y0 + gc.height_cells * cfg.cell_m;
        ws = {x0, y0, x1, y0, x1, y1, x0, y1};
    }
    if (ws.size() % 2 || cov_workspace_create(ws.data(), ws.size() / 2, &c->workspace_) != COV_OK)
        return fail("[map] workspace polygon invalid (needs >= 3 finite vertices, non-zero area)");
    for (size_t i = 0; i < cfg.holes_xy_m.size(); i++) {
        const auto &h = cfg.holes_xy_m[i];
        if (h.size() % 2 || cov_workspace_add_hole(c->workspace_, h.data(), h.size() / 2) != COV_OK)
            return fail("[map] keep-out hole " + std::to_string(i) + " invalid");
    }
    if (cov_region_create(&gc, c->workspace_, &c->region_) != COV_OK ||
        cov_region_cells(c->region_) == 0)
        return fail("[map] workspace polygon covers no cell of the grid");
    c->curve_ = cfg.default_curve;
    return c;
}

bool MapCore::restore(const cov_grid_t *base, int64_t last_window_id, int64_t utime,
                      std::string *err) {
    if (!base || cov_grid_assign(base_, base) != COV_OK) {
        if (err)
            *err = "checkpoint grid geometry or levels differ from the [map] config";
        return false;
    }
    last_window_ = last_window_id;
    last_utime_ = utime;
    legs_.clear();
    last_legs_.clear();
    clear_undo(); // the last window's legs are unknown: no redo
    fold_tiles_.clear();
    has_pending_redo_ = false;
    rebuild_live(true);
    resync_ = true;
    publish_pending_ = true;
    return true;
}

bool MapCore::reject(int64_t *counter, const std::string &why) {
    ++*counter;
    last_error_ = why;
    return false;
}

bool MapCore::time_ok(int64_t utime, const char *what) {
    (void)what;
    if (!utime_plausible(utime))
        return false;
    if (last_utime_ > 0 && dt_s(last_utime_, utime) > cfg_.max_time_jump_s)
        return false;
    return true;
}

const cov_lookmodel_t *MapCore::lookmodel(const std::string &curve) {
    auto it = models_.find(curve);
    if (it != models_.end())
        return it->second;
    auto cv = curves_.find(curve);
    if (cv == curves_.end())
        return nullptr;
    cov_lookmodel_t *lm = nullptr;
    if (cov_lookmodel_create(cv->second, &levels_, &lm) != COV_OK)
        return nullptr;
    models_[curve] = lm;
    return lm;
}

bool MapCore::on_sonar(const sonar_t &m) {
    if (!time_ok(m.utime, "SONAR"))
        return reject(&counters_.sonar_rejected, "SONAR utime out of range");
    if (!std::isfinite(m.range_m) || m.range_m < 0)
        return reject(&counters_.sonar_rejected, "SONAR range_m not finite or negative");
    if (m.on && !curves_.count(m.curve))
        return reject(&counters_.sonar_rejected, "SONAR curve '" + m.curve + "' unknown");
    ++counters_.sonar_accepted;
    if (m.utime > last_utime_)
        last_utime_ = m.utime;
    SonarState st{m.utime, m.on != 0, m.on ? m.curve : curve_};
    auto it = std::upper_bound(sonar_hist_.begin(), sonar_hist_.end(), m.utime,
                               [](int64_t t, const SonarState &x) { return t < x.utime; });
    sonar_hist_.insert(it, st);
    if (m.on)
        curve_ = m.curve;
    return true;
}

const MapCore::SonarState *MapCore::sonar_at(int64_t utime) const {
    const SonarState *best = nullptr;
    for (const auto &s : sonar_hist_) {
        if (s.utime > utime)
            break;
        best = &s;
    }
    return best;
}

int8_t MapCore::mode_at(int64_t utime) const {
    int8_t mode = -1;
    for (const auto &m : mode_hist_) {
        if (m.utime > utime)
            break;
        mode = m.mode;
    }
    return mode;
}

void MapCore::prune_history(int64_t utime) {
    // keep the entry in force at utime and everything after it
    auto prune = [utime](auto &v) {
        size_t keep_from = 0;
        for (size_t i = 0; i < v.size(); i++)
            if (v[i].utime <= utime)
                keep_from = i;
        if (keep_from > 0)
            v.erase(v.begin(), v.begin() + static_cast<long>(keep_from));
    };
    prune(sonar_hist_);
    prune(mode_hist_);
}

bool MapCore::on_vehicle(const vehicle_t &m) {
    if (!time_ok(m.utime, "VEHICLE"))
        return reject(&counters_.vehicle_rejected, "VEHICLE utime out of range");
    if (m.mode < vehicle_t::MODE_SURFACED || m.mode > vehicle_t::MODE_IDLE)
        return reject(&counters_.vehicle_rejected,
                      "VEHICLE mode " + std::to_string(m.mode) + " unknown");
    ++counters_.vehicle_accepted;
    if (m.utime > last_utime_)
        last_utime_ = m.utime;
    auto it = std::upper_bound(mode_hist_.begin(), mode_hist_.end(), m.utime,
                               [](int64_t t, const ModeState &x) { return t < x.utime; });
    mode_hist_.insert(it, ModeState{m.utime, m.mode});
    return true;
}

void MapCore::close_leg() {
    if (legs_.empty() || !legs_.back().open)
        return;
    legs_.back().open = false;
    if (legs_.back().samples.size() < 2)
        legs_.pop_back(); // a single pose looks at nothing
}

bool MapCore::apply_leg(cov_grid_t *g, Leg &leg, bool all) {
    const cov_lookmodel_t *lm = lookmodel(leg.curve);
    if (!lm || leg.samples.size() < 2)
        return true;
    if (g == live_)
        live_changed_ = true;
    const cov_pose_sample_t *s = leg.samples.data();
    size_t n = leg.samples.size();
    double first = 0, last = 0;
    if (all || !suffix_exact_) {
        cov_pass_span_m(s, n, &leg.axis, &first, &last);
    } else {
        // The new part [a_done_m, last) of an open leg, from the samples that
        // can matter: those from the last record at or before a_done_m on.
        // The pass keeps the records (samples advancing along the axis); a
        // suffix starting at a record keeps the same records after it, so
        // every cell of the range is interpolated between the same two
        // samples with the same doubles, and the suffix's band (its samples'
        // cross-track extent, largest sigma and smallest heading cosine)
        // still holds every cell the range can look at: the result is bit
        // for bit that of the whole leg (suffix_exact_: the heading cosine
        // stays above the pass's 0.25 floor). `last` is the largest along-
        // track coordinate, i.e. the last record's, as cov_pass_span_m gives.
        for (; leg.rec_scanned < n; leg.rec_scanned++) {
            const cov_pose_sample_t &p = s[leg.rec_scanned];
            const double a = cov_pass_along_m(&leg.axis, p.x_m, p.y_m);
            if (leg.recs.empty() || a > leg.rec_max_m) {
                leg.recs.push_back(leg.rec_scanned);
                leg.rec_max_m = a;
            }
        }
        auto along = [&](size_t i) { return cov_pass_along_m(&leg.axis, s[i].x_m, s[i].y_m); };
        while (leg.rec_from + 1 < leg.recs.size() &&
               along(leg.recs[leg.rec_from + 1]) <= leg.a_done_m)
            leg.rec_from++;
        last = leg.rec_max_m;
        const size_t i0 = leg.recs[leg.rec_from];
        s += i0;
        n -= i0;
    }
    const double from = all ? -INFINITY : leg.a_done_m;
    const double to = all ? leg.a_done_m : last;
    cov_status_t st = cov_pass_apply_range(g, lm, s, n, &leg.axis, from, to, nullptr);
    if (!all && st == COV_OK)
        leg.a_done_m = last;
    if (st != COV_OK)
        last_error_ = std::string("pass update failed: ") + cov_status_str(st);
    return st == COV_OK;
}

void MapCore::extend_leg(Leg &leg, const cov_pose_sample_t &s) {
    leg.samples.push_back(s);
    apply_leg(live_, leg, false);
}

bool MapCore::on_nav(const nav_t &m) {
    if (!time_ok(m.utime, "NAV"))
        return reject(&counters_.nav_rejected, "NAV utime out of range");
    if (have_prev_nav_ && m.utime <= prev_nav_.utime)
        return reject(&counters_.nav_rejected,
                      "NAV utime " + std::to_string(m.utime) + " not after the previous NAV");
    if (!finite_all({m.x_m, m.y_m, m.heading_rad}))
        return reject(&counters_.nav_rejected, "NAV position or heading not finite");
    if (!cov2_ok(m.pos_cov, cfg_.max_position_std_m))
        return reject(&counters_.nav_rejected,
                      "NAV pos_cov not symmetric positive semi-definite or too large");
    if (m.window_id < 0)
        return reject(&counters_.nav_rejected, "NAV window_id negative");
    ++counters_.nav_accepted;
    if (m.utime > last_utime_)
        last_utime_ = m.utime;

    cov_pose_sample_t s{};
    s.utime = m.utime;
    s.x_m = m.x_m;
    s.y_m = m.y_m;
    s.heading_rad = wrap_pi(m.heading_rad);
    s.cov_xx_m2 = m.pos_cov[0];
    s.cov_xy_m2 = 0.5 * (m.pos_cov[1] + m.pos_cov[2]);
    s.cov_yy_m2 = m.pos_cov[3];

    const SonarState *sonar = sonar_at(m.utime);
    const bool surveying = sonar && sonar->on && mode_at(m.utime) == vehicle_t::MODE_ON_TRACK &&
                           m.window_id > last_window_;
    const std::string &curve = sonar ? sonar->curve : cfg_.default_curve;
    double turn_rate = 0;
    if (have_prev_nav_)
        turn_rate = std::fabs(wrap_pi(s.heading_rad - prev_nav_.heading_rad)) /
                    (static_cast<double>(s.utime - prev_nav_.utime) * 1e-6);
    if (surveying) {
        Leg *open = (!legs_.empty() && legs_.back().open) ? &legs_.back() : nullptr;
        if (open && (open->window_id != m.window_id || open->curve != curve ||
                     std::fabs(wrap_pi(s.heading_rad - open->axis_heading_rad)) >
                         cfg_.straight_tol_deg * kDeg)) {
            close_leg();
            open = nullptr;
        }
        if (open) {
            extend_leg(*open, s);
        } else if (!have_prev_nav_ || turn_rate <= cfg_.max_turn_rate_deg_s * kDeg) {
            Leg leg;
            leg.window_id = m.window_id;
            leg.curve = curve;
            leg.samples.push_back(s);
            leg.axis_heading_rad = s.heading_rad;
            cov_pass_axis_from_heading(s.x_m, s.y_m, s.heading_rad, &leg.axis);
            leg.a_done_m = 0.0;
            legs_.push_back(std::move(leg));
        }
    } else {
        close_leg();
    }
    prev_nav_ = s;
    have_prev_nav_ = true;
    prune_history(m.utime);
    if (m.utime >= next_publish_utime_) {
        apply_pending_redo();
        publish(m.utime);
    }
    return true;
}

bool MapCore::on_trajectory(const nav_trajectory_t &m) {
    int64_t *rej = &counters_.trajectory_rejected;
    if (!time_ok(m.utime, "NAV_TRAJECTORY"))
        return reject(rej, "NAV_TRAJECTORY utime out of range");
    if (m.n_samples < 1 || static_cast<size_t>(m.n_samples) != m.samples.size())
        return reject(rej, "NAV_TRAJECTORY n_samples " + std::to_string(m.n_samples) +
                               " does not match its samples");
    const bool redo = m.window_id == last_window_ && last_window_ >= 0;
    if (m.window_id < last_window_)
        return reject(rej, "NAV_TRAJECTORY window " + std::to_string(m.window_id) +
                               " older than the last folded window " +
                               std::to_string(last_window_));
    std::vector<cov_pose_sample_t> tr;
    tr.reserve(m.samples.size());
    for (size_t i = 0; i < m.samples.size(); i++) {
        const nav_sample_t &p = m.samples[i];
        if (!finite_all({p.x_m, p.y_m, p.heading_rad}) ||
            !cov2_ok(p.pos_cov, cfg_.max_position_std_m) ||
            (i > 0 && p.utime < m.samples[i - 1].utime) || !utime_plausible(p.utime))
            return reject(rej, "NAV_TRAJECTORY sample " + std::to_string(i) +
                                   " invalid (non-finite, covariance not PSD, or time order)");
        cov_pose_sample_t s{};
        s.utime = p.utime;
        s.x_m = p.x_m;
        s.y_m = p.y_m;
        s.heading_rad = wrap_pi(p.heading_rad);
        s.cov_xx_m2 = p.pos_cov[0];
        s.cov_xy_m2 = 0.5 * (p.pos_cov[1] + p.pos_cov[2]);
        s.cov_yy_m2 = p.pos_cov[3];
        tr.push_back(s);
    }
    ++counters_.trajectory_accepted;
    if (m.utime > last_utime_)
        last_utime_ = m.utime;

    // A window folded before, re-published (covnav extends it to each later
    // fix of the same surfacing, ~1 Hz), is refolded at most once per
    // publication: the latest version waits for the next publication time
    // (or a newer window, or publish_now()). Every publication still shows the
    // latest smoothed poses received before it.
    if (redo && m.utime < next_publish_utime_) {
        pending_redo_ = std::move(tr);
        has_pending_redo_ = true;
        ++counters_.redo_deferred;
        return true;
    }
    if (redo)
        has_pending_redo_ = false; // superseded by this one
    apply_pending_redo();
    fold_window(tr, m.window_id, redo);
    publish(m.utime);
    return true;
}

void MapCore::apply_pending_redo() {
    if (!has_pending_redo_)
        return;
    has_pending_redo_ = false;
    fold_window(pending_redo_, last_window_, true);
}

void MapCore::fold_window(const std::vector<cov_pose_sample_t> &tr, int64_t window_id, bool redo) {
    // Fold: legs of this window (and of any older window whose trajectory was
    // never received: their filtered looks become final) into the base. A
    // window folded before (re-published, extended to a later fix) is redone
    // from the base as it was before it.
    if (!legs_.empty() && legs_.back().open && legs_.back().window_id <= window_id)
        close_leg();
    std::vector<Leg> fold, keep;
    for (Leg &leg : legs_)
        (leg.window_id > window_id ? keep : fold).push_back(std::move(leg));
    // The base from before the last window is kept as an undo journal: the
    // first content of every tile the fold changes (the grid's write hook).
    // A redo restores those tiles and folds again; a new window starts a new
    // journal.
    std::vector<size_t> changed;
    if (redo) {
        for (const auto &u : undo_) {
            const int32_t tx =
                static_cast<int32_t>(u.first % static_cast<size_t>(cov_grid_tiles_x(base_)));
            const int32_t ty =
                static_cast<int32_t>(u.first / static_cast<size_t>(cov_grid_tiles_x(base_)));
            if (u.second.empty()) {
                cov_grid_tile_drop(base_, tx, ty);
            } else if (cov_grid_tile_set(base_, tx, ty, u.second.data()) != COV_OK) {
                last_error_ = "out of memory restoring the base";
            }
            changed.push_back(u.first);
        }
        fold.insert(fold.begin(), last_legs_.begin(), last_legs_.end());
    }
    clear_undo();
    cov_grid_set_write_hook(base_, &MapCore::journal_hook, this);
    for (const Leg &leg : fold)
        fold_leg(leg, tr, window_id);
    cov_grid_set_write_hook(base_, nullptr, nullptr);
    for (const auto &u : undo_)
        changed.push_back(u.first);
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    fold_tiles_ = std::move(changed);
    last_legs_ = std::move(fold);
    legs_ = std::move(keep);
    if (!redo)
        ++windows_folded_;
    last_window_ = window_id;
    rebuild_live(false);
    out_.checkpoint_due = true;
}

void MapCore::fold_leg(const Leg &leg, const std::vector<cov_pose_sample_t> &tr, int64_t window) {
    Leg fin;
    fin.window_id = leg.window_id;
    fin.curve = leg.curve;
    const int64_t t0 = leg.samples.front().utime, t1 = leg.samples.back().utime;
    if (leg.window_id == window && t0 >= tr.front().utime && t1 <= tr.back().utime) {
        fin.samples.push_back(at_time(tr, t0));
        for (const auto &s : tr)
            if (s.utime > t0 && s.utime < t1)
                fin.samples.push_back(s);
        fin.samples.push_back(at_time(tr, t1));
    } else {
        fin.samples = leg.samples; // not covered by the smoothed window: filtered poses
    }
    fin.axis_heading_rad = fin.samples.front().heading_rad;
    cov_pass_axis_from_heading(fin.samples.front().x_m, fin.samples.front().y_m,
                               fin.axis_heading_rad, &fin.axis);
    double first = 0, last = 0;
    cov_pass_span_m(fin.samples.data(), fin.samples.size(), &fin.axis, &first, &last);
    fin.a_done_m = last;
    apply_leg(base_, fin, true);
}

// Tiles of g written since `generation`, and tiles g holds that `other` does
// not (a pass reserves, i.e. allocates all ones without a stamp, every tile it
// may write): where g may differ from a grid that equalled `other` then.
std::vector<size_t> MapCore::tiles_written_since(const cov_grid_t *g, uint64_t generation,
                                                 const cov_grid_t *other) const {
    std::vector<size_t> out;
    const int32_t TX = cov_grid_tiles_x(g), TY = cov_grid_tiles_y(g);
    for (int32_t ty = 0; ty < TY; ty++)
        for (int32_t tx = 0; tx < TX; tx++)
            if (cov_grid_tile_generation(g, tx, ty) > generation ||
                (cov_grid_tile(g, tx, ty) && !cov_grid_tile(other, tx, ty)))
                out.push_back(static_cast<size_t>(ty) * static_cast<size_t>(TX) +
                              static_cast<size_t>(tx));
    return out;
}

void MapCore::share_tiles(cov_grid_t *dst, const cov_grid_t *src,
                          const std::vector<size_t> &slots) {
    // dst's tiles become src's (dropped where src has none), sharing src's
    // memory until one of them writes the tile: live costs memory only for
    // the tiles the open windows' legs wrote
    const int32_t TX = cov_grid_tiles_x(src);
    for (size_t i : slots) {
        const int32_t tx = static_cast<int32_t>(i % static_cast<size_t>(TX));
        const int32_t ty = static_cast<int32_t>(i / static_cast<size_t>(TX));
        if (cov_grid_tile_share(dst, src, tx, ty) != COV_OK)
            last_error_ = "map tile share failed";
    }
}

void MapCore::journal_hook(void *ctx, int32_t tx, int32_t ty, const cov_q16_t *old) {
    MapCore *c = static_cast<MapCore *>(ctx);
    const size_t i = static_cast<size_t>(ty) * static_cast<size_t>(cov_grid_tiles_x(c->base_)) +
                     static_cast<size_t>(tx);
    if (c->undo_mark_[i])
        return; // its content before the fold is kept already
    c->undo_mark_[i] = 1;
    c->undo_.emplace_back(i, old ? std::vector<cov_q16_t>(old, old + c->ones_.size())
                                 : std::vector<cov_q16_t>());
}

void MapCore::clear_undo() {
    for (const auto &u : undo_)
        undo_mark_[u.first] = 0;
    undo_.clear();
}

size_t MapCore::memory_bytes() const {
    // a tile buffer the grids share is held once
    const cov_grid_t *g[3] = {live_, base_, pub_};
    return cov_grid_memory_bytes_of(g, 3) + undo_bytes();
}

size_t MapCore::undo_bytes() const {
    size_t b = undo_mark_.size();
    for (const auto &u : undo_)
        b += sizeof u + u.second.size() * sizeof(cov_q16_t);
    return b;
}

void MapCore::rebuild_live(bool all) {
    // live = base + the provisional legs of the open windows. live differs
    // from base only on tiles written since the last rebuild (provisional legs,
    // stamped after live_sync_gen_) and on the tiles this fold wrote in base
    // (fold_tiles_): those are copied from base and the open windows' legs
    // re-applied, the same bytes a copy of the whole base would give.
    live_changed_ = true;
    std::vector<size_t> slots;
    if (all) {
        const size_t n = static_cast<size_t>(cov_grid_tiles_x(live_)) *
                         static_cast<size_t>(cov_grid_tiles_y(live_));
        slots.resize(n);
        for (size_t i = 0; i < n; i++)
            slots[i] = i;
    } else {
        slots = tiles_written_since(live_, live_sync_gen_, base_);
        slots.insert(slots.end(), fold_tiles_.begin(), fold_tiles_.end());
        std::sort(slots.begin(), slots.end());
        slots.erase(std::unique(slots.begin(), slots.end()), slots.end());
    }
    share_tiles(live_, base_, slots);
    live_sync_gen_ = cov_grid_generation(live_);
    for (Leg &leg : legs_)
        apply_leg(live_, leg, true);
}

bool MapCore::self_check(std::string *why) {
    auto fail = [why](const std::string &w) {
        if (why)
            *why = w;
        return false;
    };
    cov_grid_t *ref = nullptr;
    if (cov_grid_clone(base_, &ref) != COV_OK)
        return fail("out of memory");
    for (const Leg &leg : legs_) {
        Leg copy = leg;
        apply_leg(ref, copy, true);
    }
    const bool live_ok = cov_grid_equal(ref, live_) == 1;
    cov_grid_destroy(ref);
    if (!live_ok)
        return fail("live differs from base + the open windows' legs");
    // the undo journal: one entry per marked tile, and only the last fold's tiles
    size_t marked = 0;
    for (uint8_t m : undo_mark_)
        marked += m;
    if (marked != undo_.size())
        return fail("undo journal marks and entries disagree");
    for (const auto &u : undo_)
        if (!std::binary_search(fold_tiles_.begin(), fold_tiles_.end(), u.first))
            return fail("undo journal holds a tile the last fold did not write");
    if (have_criteria_ && !live_changed_) {
        const cov_criteria_t c = criteria();
        if (c.cells != criteria_.cells || c.cells_seen != criteria_.cells_seen ||
            c.mean != criteria_.mean || c.frac16 != criteria_.frac16 ||
            c.met16 != criteria_.met16 || c.met17 != criteria_.met17)
            return fail("incremental criteria differ from a full evaluation");
    }
    // what publish() compares with: every tile not written since the last
    // publication is, byte for byte, the one published (else a changed tile
    // could go unsent)
    if (publication_ > 0) {
        for (int32_t ty = 0; ty < cov_grid_tiles_y(live_); ty++)
            for (int32_t tx = 0; tx < cov_grid_tiles_x(live_); tx++)
                if (cov_grid_tile_generation(live_, tx, ty) <= live_pub_gen_ &&
                    differs_from_published(tx, ty))
                    return fail("a tile unwritten since the last publication differs from the "
                                "published one");
    }
    return true;
}

bool MapCore::differs_from_published(int32_t tx, int32_t ty) const {
    const cov_q16_t *a = cov_grid_tile(live_, tx, ty);
    const cov_q16_t *b = cov_grid_tile(pub_, tx, ty);
    if (a == b)
        return false; // the same memory (or both nothing seen)
    return std::memcmp(a ? a : ones_.data(), b ? b : ones_.data(), cov_grid_tile_bytes(live_)) != 0;
}

cov_criteria_t MapCore::criteria() const {
    cov_criteria_t c{};
    cov_criteria_eval(live_, region_, &cfg_.objective, &c);
    return c;
}

void MapCore::publish_now() {
    apply_pending_redo();
    publish(last_utime_);
}

int64_t MapCore::tile_version(int32_t tx, int32_t ty) const {
    const int32_t TX = cov_grid_tiles_x(live_), TY = cov_grid_tiles_y(live_);
    if (tx < 0 || ty < 0 || tx >= TX || ty >= TY)
        return 0;
    return version_[static_cast<size_t>(ty) * static_cast<size_t>(TX) + static_cast<size_t>(tx)];
}

int MapCore::on_resync(const coverage_resync_t &r) {
    ++counters_.resync_requests;
    const int32_t TX = cov_grid_tiles_x(live_), TY = cov_grid_tiles_y(live_);
    if (r.full || epoch_ == 0 || r.epoch != epoch_ || r.tiles_x != TX || r.n_tiles < 0 ||
        static_cast<size_t>(r.n_tiles) != r.tiles.size()) {
        ++counters_.resync_full;
        resync_ = true;
        return -1;
    }
    const int64_t n = static_cast<int64_t>(TX) * TY;
    int queued = 0;
    for (int32_t idx : r.tiles) {
        if (idx < 0 || idx >= n || requested_[static_cast<size_t>(idx)])
            continue;
        requested_[static_cast<size_t>(idx)] = 1;
        any_requested_ = true;
        ++queued;
    }
    counters_.tiles_requested += queued;
    return queued;
}

void MapCore::publish(int64_t utime) {
    const cov_grid_config_t *gc = cov_grid_config(live_);
    const int K = gc->levels.k;
    const size_t nv = static_cast<size_t>(COV_TILE_CELLS) * static_cast<size_t>(K);
    const bool full = resync_;
    if (epoch_ == 0)
        epoch_ = std::max<int64_t>(utime, 1);
    // The tiles of this publication: changed ones (and in a full one every
    // allocated tile of the live map), plus the unchanged ones a repair
    // request named that are in the table.
    struct Send {
        int32_t tx, ty;
        bool changed;
    };
    std::vector<Send> send;
    const std::vector<cov_q16_t> &ones = ones_;
    const int32_t TX = cov_grid_tiles_x(live_), TY = cov_grid_tiles_y(live_);
    auto idx = [TX](int32_t tx, int32_t ty) {
        return static_cast<size_t>(ty) * static_cast<size_t>(TX) + static_cast<size_t>(tx);
    };
    // A tile the subscribers hold can differ from live only if it was written
    // since the last publication (stamped after live_pub_gen_), and then only
    // if its bytes differ from the published ones (pub_, which shares live's
    // tile memory: it costs a copy only of the tiles live wrote since): those
    // are sent with a new version. A full publication sends every allocated
    // tile; a repair request adds the named tiles that are in the table.
    for (int32_t ty = 0; ty < TY; ty++)
        for (int32_t tx = 0; tx < TX; tx++) {
            const size_t i = idx(tx, ty);
            const bool asked = any_requested_ && requested_[i];
            const bool written = cov_grid_tile_generation(live_, tx, ty) > live_pub_gen_;
            const bool changed = written && differs_from_published(tx, ty);
            if (written)
                cov_grid_tile_share(pub_, live_, tx, ty); // the same bytes now
            if (full ? cov_grid_tile(live_, tx, ty) != nullptr
                     : (changed || (asked && version_[i] > 0))) {
                send.push_back({tx, ty, changed});
                if (!full && !changed)
                    ++counters_.tiles_resent;
            } else if (written && !changed) {
                ++counters_.tiles_unchanged;
            }
        }
    if (full)
        cov_grid_assign(pub_, live_); // the subscribers now hold exactly live
    if (any_requested_) {
        std::fill(requested_.begin(), requested_.end(), 0);
        any_requested_ = false;
    }
    // A full batch always carries at least one tile, so that a mirror that
    // needs a resync can recognise it even while the map is still empty.
    if (full && send.empty())
        send.push_back({0, 0, false});
    ++publication_;
    // versions: a written tile takes this publication's number; after a full
    // publication a tile live does not hold is all ones (version 0, not in the
    // table)
    for (const Send &x : send)
        if (x.changed)
            version_[idx(x.tx, x.ty)] = publication_;
    if (full) {
        for (int32_t ty = 0; ty < TY; ty++)
            for (int32_t tx = 0; tx < TX; tx++)
                if (!cov_grid_tile(live_, tx, ty))
                    version_[idx(tx, ty)] = 0;
    }
    const int32_t n = static_cast<int32_t>(send.size());
    for (int32_t i = 0; i < n; i++) {
        const int32_t tx = send[static_cast<size_t>(i)].tx, ty = send[static_cast<size_t>(i)].ty;
        const cov_q16_t *a = cov_grid_tile(live_, tx, ty);
        const cov_q16_t *av = a ? a : ones.data();
        coverage_tile_t t;
        t.utime = utime;
        t.seq = tile_seq_++;
        t.publication = publication_;
        t.batch_size = n;
        t.batch_index = i;
        t.full = full;
        t.origin_x_m = gc->origin_x_m;
        t.origin_y_m = gc->origin_y_m;
        t.cell_m = gc->cell_m;
        t.width_cells = gc->width_cells;
        t.height_cells = gc->height_cells;
        t.k = K;
        t.levels.assign(gc->levels.w, gc->levels.w + K);
        t.tx = tx;
        t.ty = ty;
        encode_tile_values(av, nv, &t);
        t.epoch = epoch_;
        t.version = version_[idx(tx, ty)];
        out_.tiles.push_back(std::move(t));
    }
    resync_ = false;
    live_pub_gen_ = cov_grid_generation(live_);

    if (live_changed_ || !have_criteria_) {
        // per tile: only tiles written since their part was computed
        const size_t n_slots = static_cast<size_t>(TX) * static_cast<size_t>(TY);
        if (parts_.size() != n_slots) {
            parts_.assign(n_slots, cov_criteria_part_t{0.0, 0, 0});
            parts_stamp_.assign(n_slots, 0);
        }
        for (int32_t ty = 0; ty < TY; ty++)
            for (int32_t tx = 0; tx < TX; tx++) {
                const size_t i = idx(tx, ty);
                const uint64_t st = cov_grid_tile_generation(live_, tx, ty);
                if (st == parts_stamp_[i])
                    continue;
                cov_criteria_tile_part(live_, region_, &cfg_.objective, tx, ty, &parts_[i]);
                parts_stamp_[i] = st;
            }
        cov_criteria_from_parts(parts_.data(), n_slots, region_, &cfg_.objective, &criteria_);
        have_criteria_ = true;
    }
    live_changed_ = false;
    const cov_criteria_t &c = criteria_;
    coverage_status_t &s = out_.status;
    out_.has_status = true;
    s.utime = utime;
    s.publication = publication_;
    s.tile_seq_next = tile_seq_;
    s.windows_folded = windows_folded_;
    s.last_window_id = last_window_;
    s.cells = static_cast<int64_t>(c.cells);
    s.cells_seen = static_cast<int64_t>(c.cells_seen);
    s.mean_confidence = c.mean;
    s.frac16 = c.frac16;
    s.met16 = c.met16;
    s.met17 = c.met17;
    s.w_thresh = cfg_.objective.w_thresh;
    s.p2 = cfg_.objective.p2;
    s.p1 = cfg_.objective.p1;
    s.w_avg = cfg_.objective.w_avg;
    s.tiles = static_cast<int64_t>(cov_grid_tiles_allocated(live_));
    s.memory_bytes = static_cast<int64_t>(memory_bytes());
    s.provisional_legs = static_cast<int64_t>(legs_.size());
    s.nav_accepted = counters_.nav_accepted;
    s.nav_rejected = counters_.nav_rejected;
    s.trajectory_accepted = counters_.trajectory_accepted;
    s.trajectory_rejected = counters_.trajectory_rejected;
    s.sonar_accepted = counters_.sonar_accepted;
    s.sonar_rejected = counters_.sonar_rejected;
    s.vehicle_accepted = counters_.vehicle_accepted;
    s.vehicle_rejected = counters_.vehicle_rejected;
    s.checkpoints_written = counters_.checkpoints_written;
    s.checkpoint_failures = counters_.checkpoint_failures;
    s.last_error = last_error_;
    s.epoch = epoch_;
    {
        std::vector<TileVersion> table;
        for (int32_t ty = 0; ty < TY; ty++)
            for (int32_t tx = 0; tx < TX; tx++) {
                const int64_t v = version_[idx(tx, ty)];
                if (v > 0)
                    table.push_back({tx, ty, v});
            }
        encode_tile_table(TX, TY, std::move(table), &s);
    }
    next_publish_utime_ = utime + static_cast<int64_t>(cfg_.publish_period_s * 1e6);
}

MapCore::Output MapCore::take_output() {
    Output o = std::move(out_);
    out_ = Output();
    return o;
}

} // namespace cov
