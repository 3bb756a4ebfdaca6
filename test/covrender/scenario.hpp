// scenario.hpp — a small seeded lawnmower survey for the covrender tests and
// the README example images: four maps as in Fig. 1 of the paper and the LCM
// log covmap/covnav/covsim would have written.
//
// Workspace: a ws_w_m x ws_h_m box with its south-west corner at (0, 0),
// local metres. Legs run north/south, spacing_m apart, from 10 m south of the
// box to 10 m north of it. A constant compass bias makes the true path drift
// to starboard by drift_per_m metres per metre travelled (plus a seeded
// wander); the filter sees est_fraction of that drift and its position
// standard deviation grows as sigma0_m + sigma_per_m * s (s metres since the
// GPS fix at the start of the leg). Maps (same grid geometry):
//   desired    planned legs, certain poses
//   believed   filtered means treated as certain
//   estimated  filtered means with their covariance (what covmap holds)
//   actual     true poses, certain
// Everything depends only on the config (seeded std::mt19937_64).
#pragma once

#include "cov/wire/tile_codec.hpp"
#include <lcm/eventlog.h>

#include <cov/coverage_tile_t.hpp>
#include <cov/nav_t.hpp>
#include <cov/nav_trajectory_t.hpp>
#include <cov/track_t.hpp>
#include <cov/truth_t.hpp>
#include <cov/vehicle_t.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "libcov/cov.h"
#include "libcov/mapfile.h"
}
#include "libcov/handles.hpp"

namespace covrender_test {

// RAII owners: the project-wide deleters of libcov/handles.hpp.
using Grid = cov::GridPtr;
using Curve = cov::CurvePtr;
using LookModel = cov::LookModelPtr;
using Workspace = cov::WorkspacePtr;
using Region = cov::RegionPtr;

inline void check(cov_status_t st, const char *what) {
    if (st != COV_OK)
        throw std::runtime_error(std::string(what) + ": " + cov_status_str(st));
}

inline cov_levels_t levels16() {
    cov_levels_t lv{};
    const double must[] = {0.9, 0.985};
    check(cov_levels_default(16, must, 2, &lv), "cov_levels_default");
    return lv;
}

inline Grid make_grid(double x0, double y0, double cell, int w, int h) {
    cov_grid_config_t cfg{};
    cfg.origin_x_m = x0;
    cfg.origin_y_m = y0;
    cfg.cell_m = cell;
    cfg.width_cells = w;
    cfg.height_cells = h;
    cfg.levels = levels16();
    cov_grid_t *g = nullptr;
    check(cov_grid_create(&cfg, &g), "cov_grid_create");
    return Grid(g);
}

inline Grid clone(const cov_grid_t *g) {
    cov_grid_t *c = nullptr;
    check(cov_grid_clone(g, &c), "cov_grid_clone");
    return Grid(c);
}

inline LookModel lookmodel(const char *preset, const cov_grid_t *g) {
    cov_curve_t *c = nullptr;
    check(cov_curve_preset(preset, &c), "cov_curve_preset");
    Curve curve(c);
    cov_lookmodel_t *lm = nullptr;
    check(cov_lookmodel_create(curve.get(), &cov_grid_config(g)->levels, &lm),
          "cov_lookmodel_create");
    return LookModel(lm);
}

inline Workspace make_box(double x0, double y0, double x1, double y1) {
    const double xy[] = {x0, y0, x1, y0, x1, y1, x0, y1};
    cov_workspace_t *w = nullptr;
    check(cov_workspace_create(xy, 4, &w), "cov_workspace_create");
    return Workspace(w);
}

inline Region make_region(const cov_grid_t *g, const cov_workspace_t *ws) {
    cov_region_t *r = nullptr;
    check(cov_region_create(cov_grid_config(g), ws, &r), "cov_region_create");
    return Region(r);
}

struct ScenarioConfig {
    double cell_m = 0.5;
    double margin_m = 40.0; // grid beyond the workspace on every side
    double ws_w_m = 200.0;
    double ws_h_m = 300.0;
    double spacing_m = 25.0;
    double drift_per_m = 0.08; // true cross-track drift per metre travelled
    double est_fraction = 0.3; // fraction of the drift the filter sees
    double sigma0_m = 0.5;
    double sigma_per_m = 0.06;
    double speed_mps = 1.5;
    double rate_hz = 1.0;          // NAV / TRUTH / pose sample rate
    int n_legs = 0;                // 0: cover the box (ws_w / spacing + 1)
    double origin_lat_deg = 44.62; // off Halifax, Nova Scotia
    double origin_lon_deg = -63.52;
    std::uint64_t seed = 42;
    const char *curve = "cobble-10m";
};

struct Pose {
    std::int64_t utime = 0;
    double x = 0, y = 0, psi = 0, sigma = 0;
};

struct LegData {
    std::int64_t id = 0;
    double sx = 0, sy = 0, ex = 0, ey = 0; // planned
    std::vector<Pose> planned, est, truth; // same utimes
};

struct Scenario {
    ScenarioConfig cfg;
    Grid desired, believed, estimated, actual;
    std::vector<LegData> legs;

    explicit Scenario(const ScenarioConfig &c) : cfg(c) {
        const int w = static_cast<int>(std::lround((c.ws_w_m + 2 * c.margin_m) / c.cell_m));
        const int h = static_cast<int>(std::lround((c.ws_h_m + 2 * c.margin_m) / c.cell_m));
        desired = make_grid(-c.margin_m, -c.margin_m, c.cell_m, w, h);
        believed = clone(desired.get());
        estimated = clone(desired.get());
        actual = clone(desired.get());
        std::mt19937_64 rng(c.seed);
        std::normal_distribution<double> n01(0.0, 1.0);
        const int n =
            c.n_legs > 0 ? c.n_legs : static_cast<int>(std::floor(c.ws_w_m / c.spacing_m)) + 1;
        const double y0 = -10.0, y1 = c.ws_h_m + 10.0;
        const double len = y1 - y0;
        const int steps = static_cast<int>(std::lround(len / c.speed_mps * c.rate_hz));
        std::int64_t t_us = 0;
        for (int i = 0; i < n; ++i) {
            LegData L;
            L.id = i;
            const bool north = (i % 2) == 0;
            L.sx = L.ex = i * c.spacing_m;
            L.sy = north ? y0 : y1;
            L.ey = north ? y1 : y0;
            const double psi = north ? 0.0 : M_PI;
            const double nx = std::cos(psi), ny = -std::sin(psi); // starboard
            const double phase = 6.283 * std::uniform_real_distribution<double>(0, 1)(rng);
            for (int k = 0; k <= steps; ++k) {
                const double s = len * k / steps;
                const double px = L.sx, py = L.sy + (north ? s : -s);
                const double drift =
                    c.drift_per_m * s + 1.5 * std::sin(phase + s / 40.0) - 1.5 * std::sin(phase);
                Pose p{t_us, px, py, psi, 0.0};
                Pose tr{t_us, px + drift * nx, py + drift * ny, psi, 0.0};
                const double est = c.est_fraction * drift + 0.2 * n01(rng);
                Pose es{t_us, px + est * nx, py + est * ny, psi, c.sigma0_m + c.sigma_per_m * s};
                L.planned.push_back(p);
                L.truth.push_back(tr);
                L.est.push_back(es);
                t_us += static_cast<std::int64_t>(1e6 / c.rate_hz);
            }
            t_us += 60 * 1000000LL; // turn and GPS fix
            legs.push_back(std::move(L));
        }
        LookModel lm = lookmodel(c.curve, desired.get());
        for (const LegData &L : legs) {
            apply(desired.get(), lm.get(), L.planned, false);
            apply(believed.get(), lm.get(), L.est, false);
            apply(estimated.get(), lm.get(), L.est, true);
            apply(actual.get(), lm.get(), L.truth, false);
        }
    }

    static std::vector<cov_pose_sample_t> samples(const std::vector<Pose> &ps, bool with_cov) {
        std::vector<cov_pose_sample_t> s;
        for (const Pose &p : ps) {
            cov_pose_sample_t q{};
            q.utime = p.utime;
            q.x_m = p.x;
            q.y_m = p.y;
            q.heading_rad = p.psi;
            const double v = with_cov ? p.sigma * p.sigma : 0.0;
            q.cov_xx_m2 = v;
            q.cov_yy_m2 = v;
            s.push_back(q);
        }
        return s;
    }

    static void apply(cov_grid_t *g, const cov_lookmodel_t *lm, const std::vector<Pose> &ps,
                      bool with_cov) {
        std::vector<cov_pose_sample_t> s = samples(ps, with_cov);
        check(cov_pass_apply(g, lm, s.data(), s.size(), nullptr), "cov_pass_apply");
    }

    void save(const std::string &path, const cov_grid_t *g, bool with_origin = true) const {
        cov_mapfile_meta_t meta{};
        meta.utime = legs.empty() ? 0 : legs.back().est.back().utime;
        meta.last_window_id = static_cast<std::int64_t>(legs.size()) - 1;
        meta.origin_lat_deg = with_origin ? cfg.origin_lat_deg : NAN;
        meta.origin_lon_deg = with_origin ? cfg.origin_lon_deg : NAN;
        char err[256] = "";
        if (cov_mapfile_save(path.c_str(), g, &meta, err, sizeof err) != COV_OK)
            throw std::runtime_error("cov_mapfile_save " + path + ": " + err);
    }
};

// ---- LCM log writing ------------------------------------------------------------------
struct LogWriter {
    lcm_eventlog_t *log = nullptr;
    explicit LogWriter(const std::string &path) : log(lcm_eventlog_create(path.c_str(), "w")) {
        if (!log)
            throw std::runtime_error("lcm_eventlog_create " + path);
    }
    ~LogWriter() { lcm_eventlog_destroy(log); }
    LogWriter(const LogWriter &) = delete;
    LogWriter &operator=(const LogWriter &) = delete;

    void raw(const std::string &channel, std::int64_t utime, const void *data, int len) {
        lcm_eventlog_event_t ev{};
        ev.timestamp = utime;
        ev.channellen = static_cast<int32_t>(channel.size());
        ev.datalen = len;
        std::vector<char> ch(channel.begin(), channel.end());
        ch.push_back('\0');
        ev.channel = ch.data();
        ev.data = const_cast<void *>(data);
        if (lcm_eventlog_write_event(log, &ev) != 0)
            throw std::runtime_error("lcm_eventlog_write_event");
    }
    template <typename T> void msg(const std::string &channel, std::int64_t utime, const T &m) {
        std::vector<std::uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
        if (m.encode(buf.data(), 0, static_cast<int>(buf.size())) < 0)
            throw std::runtime_error("encode");
        raw(channel, utime, buf.data(), static_cast<int>(buf.size()));
    }
};

// Publish every tile of g changed since *last_gen as one batch.
inline int publish_tiles(LogWriter &w, const cov_grid_t *g, std::int64_t utime,
                         std::int64_t publication, std::int64_t *seq, std::uint64_t *last_gen,
                         const std::string &channel = "COVERAGE_TILE") {
    const cov_grid_config_t *cfg = cov_grid_config(g);
    std::vector<std::pair<int32_t, int32_t>> changed;
    size_t cur = 0;
    int32_t tx = 0, ty = 0;
    while (cov_grid_next_tile(g, &cur, &tx, &ty))
        if (cov_grid_tile_generation(g, tx, ty) > *last_gen)
            changed.emplace_back(tx, ty);
    const int k = cfg->levels.k;
    for (size_t i = 0; i < changed.size(); ++i) {
        cov::coverage_tile_t m;
        m.utime = utime;
        m.seq = (*seq)++;
        m.publication = publication;
        m.batch_size = static_cast<int32_t>(changed.size());
        m.batch_index = static_cast<int32_t>(i);
        m.full = publication == 0;
        m.origin_x_m = cfg->origin_x_m;
        m.origin_y_m = cfg->origin_y_m;
        m.cell_m = cfg->cell_m;
        m.width_cells = cfg->width_cells;
        m.height_cells = cfg->height_cells;
        m.k = k;
        m.levels.assign(cfg->levels.w, cfg->levels.w + k);
        m.tx = changed[i].first;
        m.ty = changed[i].second;
        cov::encode_tile_values(cov_grid_tile(g, m.tx, m.ty),
                                static_cast<size_t>(COV_TILE_CELLS * k), &m);
        w.msg(channel, utime, m);
    }
    *last_gen = cov_grid_generation(g);
    return static_cast<int>(changed.size());
}

// Write the scenario's log: per leg TRACK, NAV + TRUTH at rate_hz,
// NAV_TRAJECTORY at the leg end, then the COVERAGE_TILE batch of the
// estimated map after that leg (covmap folds, then publishes).
// republish > 0 adds what a real surfacing looks like: the planner's next
// TRACK, then the same window re-published republish times, 1 s apart (covnav
// extends a window to each fix of one surfacing).
// with_vehicle adds VEHICLE as the helm sends it: a start at the surface whose
// fixes close window 0 before any track, then a track-finished event before
// each leg's window (leg i's window is then window_id i + 1).
inline void write_log(const Scenario &sc, const std::string &path, bool with_truth = true,
                      int republish = 0, bool with_vehicle = false) {
    LogWriter w(path);
    const cov_grid_config_t *gc = cov_grid_config(sc.desired.get());
    Grid mirror =
        make_grid(gc->origin_x_m, gc->origin_y_m, gc->cell_m, gc->width_cells, gc->height_cells);
    LookModel lm = lookmodel(sc.cfg.curve, mirror.get());
    std::int64_t seq = 0, pub = 0;
    std::uint64_t last_gen = 0;
    const std::int64_t id_offset = with_vehicle ? 1 : 0;
    if (with_vehicle && !sc.legs.empty()) {
        const std::int64_t t0 = sc.legs.front().planned.front().utime - 10000000;
        cov::vehicle_t v{};
        v.utime = t0;
        v.event = cov::vehicle_t::EVENT_SURFACED;
        v.mode = cov::vehicle_t::MODE_SURFACED;
        v.track_id = -1;
        w.msg("VEHICLE", v.utime, v);
        cov::nav_trajectory_t start;
        start.utime = start.window_start_utime = start.window_end_utime = t0 + 5000000;
        start.window_id = 0;
        start.smoothed = true;
        start.fix_x_m = start.fix_y_m = 0.0;
        start.fix_test_ratio = 0.1;
        start.n_samples = 0;
        w.msg("NAV_TRAJECTORY", start.utime, start);
    }
    for (size_t li = 0; li < sc.legs.size(); ++li) {
        const LegData &L = sc.legs[li];
        cov::track_t t;
        t.utime = L.planned.front().utime;
        t.track_id = L.id;
        t.start_x_m = L.sx;
        t.start_y_m = L.sy;
        t.end_x_m = L.ex;
        t.end_y_m = L.ey;
        t.speed_mps = sc.cfg.speed_mps;
        t.reason = "lawnmower leg " + std::to_string(L.id);
        w.msg("TRACK", t.utime, t);
        for (size_t i = 0; i < L.est.size(); ++i) {
            const Pose &e = L.est[i];
            cov::nav_t n;
            n.utime = e.utime;
            n.x_m = e.x;
            n.y_m = e.y;
            n.heading_rad = e.psi;
            n.pos_cov[0] = n.pos_cov[3] = e.sigma * e.sigma;
            n.pos_cov[1] = n.pos_cov[2] = 0.0;
            n.heading_var_rad2 = 1e-4;
            n.vel_east_mps = 0;
            n.vel_north_mps = 0;
            n.n_state = 0;
            n.n_cov = 0;
            n.status = cov::nav_t::STATUS_DEAD_RECKONING;
            n.last_fix_utime = L.est.front().utime;
            n.window_id = L.id;
            w.msg("NAV", n.utime, n);
            if (with_truth) {
                const Pose &p = L.truth[i];
                cov::truth_t tr{};
                tr.utime = p.utime;
                tr.x_m = p.x;
                tr.y_m = p.y;
                tr.heading_rad = p.psi;
                tr.dvl_scale = 1.0;
                tr.track_id = L.id;
                w.msg("TRUTH", tr.utime, tr);
            }
        }
        const std::int64_t tend = L.est.back().utime;
        if (with_vehicle) {
            cov::vehicle_t v{};
            v.utime = tend - 1000000;
            v.event = cov::vehicle_t::EVENT_TRACK_FINISHED;
            v.mode = cov::vehicle_t::MODE_SURFACED;
            v.track_id = L.id;
            w.msg("VEHICLE", v.utime, v);
        }
        cov::nav_trajectory_t tj;
        tj.utime = tend;
        tj.window_id = L.id + id_offset;
        tj.window_start_utime = L.est.front().utime;
        tj.window_end_utime = tend;
        tj.smoothed = true;
        tj.fix_x_m = L.truth.back().x;
        tj.fix_y_m = L.truth.back().y;
        tj.fix_test_ratio = 0.1;
        tj.n_samples = 0;
        w.msg("NAV_TRAJECTORY", tend, tj);
        Scenario::apply(mirror.get(), lm.get(), L.est, true);
        publish_tiles(w, mirror.get(), tend, pub++, &seq, &last_gen);
        if (republish > 0 && li + 1 < sc.legs.size()) {
            const LegData &next = sc.legs[li + 1];
            cov::track_t nt = t;
            nt.track_id = next.id;
            nt.start_x_m = next.sx;
            nt.start_y_m = next.sy;
            nt.end_x_m = next.ex;
            nt.end_y_m = next.ey;
            w.msg("TRACK", tend, nt);
        }
        for (int k = 1; k <= republish; ++k) {
            tj.utime = tend + k * 1000000;
            tj.window_end_utime = tj.utime;
            w.msg("NAV_TRAJECTORY", tj.utime, tj);
        }
    }
}

// A small, fast version of the survey for unit tests: 2 m cells, a 100 x 150 m
// box, 5 legs.
inline ScenarioConfig small_config() {
    ScenarioConfig c;
    c.cell_m = 2.0;
    c.margin_m = 20.0;
    c.ws_w_m = 100.0;
    c.ws_h_m = 150.0;
    c.rate_hz = 0.5;
    return c;
}

} // namespace covrender_test
