// map_core.cpp - see map_core.hpp; the building and checking of the parts is
// in map_core_create.cpp.
#include "map_core.hpp"

#include "cov/common/samples.hpp"
#include "cov/wire/lcm_convert.hpp"

#include <algorithm>
#include <cmath>

namespace cov {
namespace {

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

// covmap wraps the heading into (-pi, pi]; the conversion is cov_wire's.
template <typename Msg> cov_pose_sample_t to_pose(const Msg &m) {
    cov_pose_sample_t s = to_pose_sample(m);
    s.heading_rad = wrap_pi(s.heading_rad);
    return s;
}

MapSink &or_drop(MapSink *sink) {
    static MapSink drop;
    return sink ? *sink : drop;
}

} // namespace

MapCore::~MapCore() = default;

Input MapCore::restore(const cov_grid_t *base, int64_t last_window_id, int64_t utime) {
    if (!folder_.restore(base, last_window_id))
        return Input::refused("checkpoint grid geometry or levels differ from the [map] config");
    last_utime_ = utime;
    tracker_.clear_legs();
    rebuild_live(true);
    publisher_.request_full();
    return Input::ok();
}

Input MapCore::reject(int64_t *counter, const char *reason, const std::string &detail) {
    ++*counter;
    publisher_.note_error(detail.empty() ? std::string(reason) : detail);
    return Input::refused(reason);
}

bool MapCore::time_ok(int64_t utime) const {
    if (!utime_plausible(utime))
        return false;
    return !(last_utime_ > 0 && dt_s(last_utime_, utime) > cfg_.max_time_jump_s);
}

Input MapCore::on_sonar(const sonar_t &m) {
    int64_t *rej = &counters_.sonar_rejected;
    if (!time_ok(m.utime))
        return reject(rej, "SONAR utime out of range");
    if (!std::isfinite(m.range_m) || m.range_m < 0)
        return reject(rej, "SONAR range_m not finite or negative");
    if (m.on && !models_.has(m.curve))
        return reject(rej, "SONAR curve unknown", "SONAR curve '" + m.curve + "' unknown");
    ++counters_.sonar_accepted;
    last_utime_ = std::max(last_utime_, m.utime);
    tracker_.on_sonar(m.utime, m.on != 0, m.curve);
    return Input::ok();
}

Input MapCore::on_vehicle(const vehicle_t &m) {
    if (!time_ok(m.utime))
        return reject(&counters_.vehicle_rejected, "VEHICLE utime out of range");
    if (m.mode < vehicle_t::MODE_SURFACED || m.mode > vehicle_t::MODE_IDLE)
        return reject(&counters_.vehicle_rejected, "VEHICLE mode unknown",
                      "VEHICLE mode " + std::to_string(m.mode) + " unknown");
    ++counters_.vehicle_accepted;
    last_utime_ = std::max(last_utime_, m.utime);
    tracker_.on_vehicle(m.utime, m.mode);
    return Input::ok();
}

void MapCore::apply_live(Leg &leg, bool all) {
    if (leg.samples.size() >= 2 && models_.get(leg.curve))
        publisher_.live_written();
    const cov_status_t st = apply_leg(live_.get(), models_, leg, all, suffix_exact_);
    if (st != COV_OK)
        publisher_.note_error(std::string("pass update failed: ") + cov_status_str(st));
}

// A NAV's growth of the open leg is applied when live is next read (a
// publication, a fold, live(), criteria()), not at each NAV: every cell of a
// leg is looked at once, from the same two records with the same doubles,
// whichever calls split the leg (apply_leg), and the legs are applied in time
// order, so live reads the same bytes and the same tiles count as written
// since each publication; only the tiles' stamp values differ. One kernel
// call per publication instead of per NAV (25 at 5 Hz and 5 s) saves the
// per-row cost of ~25 calls that each look at a few cells per row.
void MapCore::sync_live() {
    if (!live_pending_)
        return;
    live_pending_ = false;
    for (Leg &leg : tracker_.legs())
        if (leg.live_pending) {
            leg.live_pending = false;
            apply_live(leg, false);
        }
}

Input MapCore::on_nav(const nav_t &m, MapSink *sink) {
    int64_t *rej = &counters_.nav_rejected;
    if (!time_ok(m.utime))
        return reject(rej, "NAV utime out of range");
    if (!tracker_.after_last_nav(m.utime))
        return reject(rej, "NAV utime not after the previous NAV",
                      "NAV utime " + std::to_string(m.utime) + " not after the previous NAV");
    if (!finite_all({m.x_m, m.y_m, m.heading_rad}))
        return reject(rej, "NAV position or heading not finite");
    if (!cov2_ok(m.pos_cov, cfg_.max_position_std_m))
        return reject(rej, "NAV pos_cov not symmetric positive semi-definite or too large");
    if (m.window_id < 0)
        return reject(rej, "NAV window_id negative");
    ++counters_.nav_accepted;
    last_utime_ = std::max(last_utime_, m.utime);
    const cov_pose_sample_t s = to_pose(m);
    if (Leg *grown = tracker_.on_nav(s, m.window_id, folder_.last_window())) {
        grown->live_pending = true;
        live_pending_ = true;
    }
    if (publisher_.due(m.utime)) {
        apply_pending_redo(or_drop(sink));
        publish(m.utime, or_drop(sink));
    } else {
        cool(m.utime); // a core that seldom publishes (covmission's evaluation maps) too
    }
    return Input::ok();
}

Input MapCore::on_trajectory(const nav_trajectory_t &m, MapSink *sink) {
    int64_t *rej = &counters_.trajectory_rejected;
    if (!time_ok(m.utime))
        return reject(rej, "NAV_TRAJECTORY utime out of range");
    if (m.n_samples < 0 || static_cast<size_t>(m.n_samples) != m.samples.size())
        return reject(rej, "NAV_TRAJECTORY n_samples does not match its samples",
                      "NAV_TRAJECTORY n_samples " + std::to_string(m.n_samples) +
                          " does not match its samples");
    const int64_t last = folder_.last_window();
    if (m.window_id < last)
        return reject(rej, "NAV_TRAJECTORY window older than the last folded window",
                      "NAV_TRAJECTORY window " + std::to_string(m.window_id) +
                          " older than the last folded window " + std::to_string(last));
    std::vector<cov_pose_sample_t> tr;
    tr.reserve(m.samples.size());
    for (size_t i = 0; i < m.samples.size(); i++) {
        const nav_sample_t &p = m.samples[i];
        if (!finite_all({p.x_m, p.y_m, p.heading_rad}) ||
            !cov2_ok(p.pos_cov, cfg_.max_position_std_m) ||
            (i > 0 && p.utime < m.samples[i - 1].utime) || !utime_plausible(p.utime))
            return reject(rej, "NAV_TRAJECTORY sample invalid",
                          "NAV_TRAJECTORY sample " + std::to_string(i) +
                              " invalid (non-finite, covariance not PSD, or time order)");
        tr.push_back(to_pose(p));
    }
    ++counters_.trajectory_accepted;
    counters_.trajectory_void += tr.empty();
    last_utime_ = std::max(last_utime_, m.utime);
    // A window folded before, re-published (covnav extends it to each later
    // fix of the same surfacing, ~1 Hz), is refolded at most once per
    // publication: the latest version waits for the next publication time
    // (or a newer window, or publish_now()). Every publication still shows the
    // latest smoothed poses received before it.
    const bool redo = m.window_id == last && last >= 0;
    if (redo && !publisher_.due(m.utime)) {
        folder_.defer_redo(std::move(tr));
        ++counters_.redo_deferred;
        return Input::ok();
    }
    if (redo)
        folder_.drop_pending_redo(); // superseded by this one
    apply_pending_redo(or_drop(sink));
    fold_window(tr, m.window_id, redo, or_drop(sink));
    publish(m.utime, or_drop(sink));
    return Input::ok();
}

void MapCore::apply_pending_redo(MapSink &sink) {
    if (folder_.has_pending_redo())
        fold_window(folder_.take_pending_redo(), folder_.last_window(), true, sink);
}

// The legs of this window (and of any older window whose trajectory was never
// received) become final in the base; live is rebuilt from the new base plus
// the later windows' provisional legs.
void MapCore::fold_window(const std::vector<cov_pose_sample_t> &tr, int64_t window_id, bool redo,
                          MapSink &sink) {
    sync_live();
    const std::string err = folder_.fold(tracker_.take_through(window_id), tr, window_id, redo);
    if (!err.empty())
        publisher_.note_error(err);
    rebuild_live(false);
    sink.on_checkpoint_due();
}

void MapCore::share_from_base(const std::vector<size_t> &slots) {
    // live's tiles become base's (dropped where base has none), sharing its
    // memory until one of them writes the tile: live costs memory only for
    // the tiles the open windows' legs wrote
    const size_t TX = static_cast<size_t>(cov_grid_tiles_x(live_.get()));
    for (size_t i : slots) {
        const int32_t tx = static_cast<int32_t>(i % TX);
        const int32_t ty = static_cast<int32_t>(i / TX);
        if (cov_grid_tile_share(live_.get(), folder_.base(), tx, ty) != COV_OK)
            publisher_.note_error("map tile share failed");
    }
}

void MapCore::rebuild_live(bool all) {
    // live = base + the provisional legs of the open windows. live differs
    // from base only on tiles written since the last rebuild (provisional legs,
    // stamped after live_sync_gen_, or reserved: allocated in live, not in
    // base) and on the tiles the fold wrote in base: those are taken from base
    // and the open windows' legs re-applied, the same bytes a copy of the
    // whole base would give.
    publisher_.live_written();
    const cov_grid_t *live = live_.get();
    const int32_t TX = cov_grid_tiles_x(live), TY = cov_grid_tiles_y(live);
    std::vector<size_t> slots;
    for (int32_t ty = 0; ty < TY; ty++)
        for (int32_t tx = 0; tx < TX; tx++)
            if (all || cov_grid_tile_generation(live, tx, ty) > live_sync_gen_ ||
                (cov_grid_tile_allocated(live, tx, ty) &&
                 !cov_grid_tile_allocated(folder_.base(), tx, ty)))
                slots.push_back(static_cast<size_t>(ty) * static_cast<size_t>(TX) +
                                static_cast<size_t>(tx));
    if (!all) {
        const std::vector<size_t> &f = folder_.fold_tiles();
        slots.insert(slots.end(), f.begin(), f.end());
        std::sort(slots.begin(), slots.end());
        slots.erase(std::unique(slots.begin(), slots.end()), slots.end());
    }
    share_from_base(slots);
    live_sync_gen_ = cov_grid_generation(live);
    for (Leg &leg : tracker_.legs())
        apply_live(leg, true);
}

// The grids' cold tiles compressed, every eighth of cold_after_s of message
// time (a scan of the tile directory each time; a tile goes cold at most that
// late). The open legs are applied first, so that what they wrote is dated
// now (else a core that is not read for hours would write its whole mission
// into live at the next read, all of it hot at once). ENOMEM leaves tiles
// hot: more memory, same map.
void MapCore::cool(int64_t utime) {
    const int64_t every_us = static_cast<int64_t>(cfg_.cold_after_s * 1e6 / 8.0);
    if (cfg_.cold_after_s <= 0 || utime - last_cool_utime_ < every_us)
        return;
    last_cool_utime_ = utime;
    sync_live();
    cov_grid_cool(live_.get(), utime, nullptr);
    folder_.cool(utime);
    publisher_.cool(utime);
}

void MapCore::publish(int64_t utime, MapSink &sink) {
    sync_live();
    cool(utime);
    MapState st;
    st.base = folder_.base();
    st.undo_bytes = folder_.undo_bytes();
    st.windows_folded = folder_.windows_folded();
    st.last_window_id = folder_.last_window();
    st.provisional_legs = static_cast<int64_t>(tracker_.legs().size());
    publisher_.publish(live_.get(), st, utime, sink);
}

void MapCore::publish_now(MapSink *sink) {
    apply_pending_redo(or_drop(sink));
    publish(last_utime_, or_drop(sink));
}

size_t MapCore::memory_bytes() {
    sync_live();
    // a tile buffer the grids share is held once
    const cov_grid_t *g[3] = {live_.get(), folder_.base(), publisher_.published()};
    return cov_grid_memory_bytes_of(g, 3) + folder_.undo_bytes();
}

cov_criteria_t MapCore::criteria() {
    sync_live();
    cov_criteria_t c{};
    if (cov_criteria_eval(live_.get(), region_.get(), &cfg_.objective, &c) != COV_OK)
        return cov_criteria_t{}; // only for a grid and region of other geometries
    return c;
}

bool MapCore::self_check(std::string *why) {
    sync_live();
    cov_grid_t *raw = nullptr;
    if (cov_grid_clone(folder_.base(), &raw) != COV_OK) {
        if (why)
            *why = "out of memory";
        return false;
    }
    GridPtr ref(raw);
    for (const Leg &leg : tracker_.legs()) {
        Leg copy = leg;
        if (apply_leg(ref.get(), models_, copy, true, suffix_exact_) != COV_OK) {
            if (why)
                *why = "pass update failed on the reference grid";
            return false;
        }
    }
    if (cov_grid_equal(ref.get(), live_.get()) != 1) {
        if (why)
            *why = "live differs from base + the open windows' legs";
        return false;
    }
    return folder_.check(why) && publisher_.check(live_.get(), criteria(), why);
}

} // namespace cov
