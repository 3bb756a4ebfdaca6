// map_fixture.hpp - seeded survey streams for the covmap tests.
//
// A vehicle runs north-south legs through a 200 m x 150 m grid; the filtered
// NAV poses drift from the smoothed ones (a seeded random walk plus a bias), so
// that recomputation on smoothing visibly moves coverage.
#ifndef COV_TEST_COVMAP_MAP_FIXTURE_HPP
#define COV_TEST_COVMAP_MAP_FIXTURE_HPP

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "map_core.hpp"

namespace covtest {

inline cov::MapConfig small_config() {
    cov::MapConfig c;
    c.origin_x_m = 0;
    c.origin_y_m = 0;
    c.width_m = 200;
    c.height_m = 150;
    c.cell_m = 0.5;
    c.workspace_xy_m = {20, 10, 180, 10, 180, 140, 20, 140};
    c.publish_period_s = 1.0;
    return c;
}

struct Event {
    enum Kind { kNav, kSonar, kVehicle, kTrajectory } kind;
    cov::nav_t nav;
    cov::sonar_t sonar;
    cov::vehicle_t vehicle;
    cov::nav_trajectory_t traj;
    int64_t utime() const {
        switch (kind) {
        case kNav:
            return nav.utime;
        case kSonar:
            return sonar.utime;
        case kVehicle:
            return vehicle.utime;
        default:
            return traj.utime;
        }
    }
};

struct Pose {
    int64_t utime;
    double x, y, heading, var;
};

inline cov::nav_t make_nav(const Pose &p, int64_t window) {
    cov::nav_t m{};
    m.utime = p.utime;
    m.x_m = p.x;
    m.y_m = p.y;
    m.heading_rad = p.heading;
    m.pos_cov[0] = m.pos_cov[3] = p.var;
    m.pos_cov[1] = m.pos_cov[2] = 0.0;
    m.heading_var_rad2 = 1e-4;
    m.n_state = 0;
    m.n_cov = 0;
    m.status = cov::nav_t::STATUS_DEAD_RECKONING;
    m.window_id = window;
    return m;
}

inline cov::nav_sample_t make_sample(const Pose &p) {
    cov::nav_sample_t s{};
    s.utime = p.utime;
    s.x_m = p.x;
    s.y_m = p.y;
    s.heading_rad = p.heading;
    s.pos_cov[0] = s.pos_cov[3] = p.var;
    s.heading_var_rad2 = 1e-4;
    return s;
}

/// A survey: `legs` legs 40 m apart, alternately north and south, 120 m long,
/// 1.5 m/s, NAV at nav_hz. Each leg is its own window (closed by a fix at its
/// end). Smoothed poses = truth + small noise; filtered = truth + drift.
struct Survey {
    std::vector<Event> events;
    std::vector<std::vector<Pose>> smoothed; ///< per leg
    std::vector<std::vector<Pose>> filtered; ///< per leg
};

inline Survey make_survey(uint64_t seed, int legs, double nav_hz = 5.0, double drift_mps = 0.08,
                          const std::string &curve = "cobble-10m") {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    Survey sv;
    int64_t t = 1700000000000000;
    const int64_t dt = static_cast<int64_t>(1e6 / nav_hz);
    for (int leg = 0; leg < legs; leg++) {
        const double x = 40.0 + 40.0 * leg;
        const bool north = leg % 2 == 0;
        const double y0 = north ? 15.0 : 135.0, y1 = north ? 135.0 : 15.0;
        const double heading = north ? 0.0 : 3.14159265358979323846;
        // approach: two NAV poses already on the leg heading, before the track
        // starts (the turn is over before the sonar leg begins)
        for (int k = 2; k >= 1; k--, t += dt) {
            Event ap{};
            ap.kind = Event::kNav;
            ap.nav = make_nav(
                Pose{t, x, north ? y0 - 1.5 * k / nav_hz : y0 + 1.5 * k / nav_hz, heading, 1.0},
                leg);
            sv.events.push_back(ap);
        }
        Event ev{};
        ev.kind = Event::kVehicle;
        ev.vehicle.utime = t;
        ev.vehicle.event = cov::vehicle_t::EVENT_TRACK_STARTED;
        ev.vehicle.mode = cov::vehicle_t::MODE_ON_TRACK;
        ev.vehicle.track_id = leg;
        sv.events.push_back(ev);
        Event so{};
        so.kind = Event::kSonar;
        so.sonar.utime = t + 1;
        so.sonar.on = true;
        so.sonar.range_m = 40;
        so.sonar.curve = curve;
        sv.events.push_back(so);
        t += dt;
        const double len = std::fabs(y1 - y0), speed = 1.5;
        const int n = static_cast<int>(len / speed * nav_hz);
        std::vector<Pose> sm, fi;
        double drift = 0.0;
        for (int i = 0; i <= n; i++, t += dt) {
            const double s = static_cast<double>(i) / n;
            const double y = y0 + s * (y1 - y0);
            const double wander = 1.5 * std::sin(0.05 * y + leg);
            drift += drift_mps / nav_hz + 0.05 * n01(rng);
            const double tsec = i / nav_hz;
            Pose ps{t, x + wander + 0.1 * n01(rng), y, heading, 1.0 + 0.01 * tsec};
            Pose pf{t, x + wander + drift, y + 0.3 * drift, heading + 0.002 * n01(rng),
                    1.0 + 0.05 * tsec + 0.001 * tsec * tsec};
            sm.push_back(ps);
            fi.push_back(pf);
            Event e{};
            e.kind = Event::kNav;
            e.nav = make_nav(pf, leg);
            sv.events.push_back(e);
        }
        Event off{};
        off.kind = Event::kSonar;
        off.sonar.utime = t;
        off.sonar.on = false;
        off.sonar.curve = curve;
        sv.events.push_back(off);
        Event fin{};
        fin.kind = Event::kVehicle;
        fin.vehicle.utime = t + 1;
        fin.vehicle.event = cov::vehicle_t::EVENT_SURFACED;
        fin.vehicle.mode = cov::vehicle_t::MODE_SURFACED;
        fin.vehicle.track_id = leg;
        sv.events.push_back(fin);
        t += 5 * dt;
        Event tr{};
        tr.kind = Event::kTrajectory;
        tr.traj.utime = t;
        tr.traj.window_id = leg;
        tr.traj.window_start_utime = sm.front().utime;
        tr.traj.window_end_utime = sm.back().utime;
        tr.traj.smoothed = true;
        // decimated to 1 Hz, plus both ends
        for (size_t i = 0; i < sm.size(); i++)
            if (i % static_cast<size_t>(nav_hz) == 0 || i + 1 == sm.size())
                tr.traj.samples.push_back(make_sample(sm[i]));
        tr.traj.n_samples = static_cast<int32_t>(tr.traj.samples.size());
        sv.events.push_back(tr);
        t += dt;
        sv.smoothed.push_back(sm);
        sv.filtered.push_back(fi);
    }
    return sv;
}

/// Feed one event; its outputs go to sink (nullptr: dropped). Fails with the
/// core's reason when the event is refused.
inline ::testing::AssertionResult feed(cov::MapCore &c, const Event &e,
                                       cov::MapSink *sink = nullptr) {
    cov::Input in;
    switch (e.kind) {
    case Event::kNav:
        in = c.on_nav(e.nav, sink);
        break;
    case Event::kSonar:
        in = c.on_sonar(e.sonar);
        break;
    case Event::kVehicle:
        in = c.on_vehicle(e.vehicle);
        break;
    default:
        in = c.on_trajectory(e.traj, sink);
        break;
    }
    if (in)
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "refused: " << in.reason;
}

inline std::unique_ptr<cov::MapCore> make_core(const cov::MapConfig &cfg = small_config()) {
    try {
        return cov::MapCore::create(cfg, {});
    } catch (const cov::ConfigError &e) {
        ADD_FAILURE() << e.what();
        return nullptr;
    }
}

/// Mean of E[W] over every cell of a grid (not only the workspace).
inline double grid_mean(const cov_grid_t *g) {
    const cov_grid_config_t *gc = cov_grid_config(g);
    double s = 0;
    for (int32_t iy = 0; iy < gc->height_cells; iy++)
        for (int32_t ix = 0; ix < gc->width_cells; ix++) {
            const cov_q16_t *c = cov_grid_cell(g, ix, iy);
            s += c ? cov_hist_mean(&gc->levels, c) : 0.5;
        }
    return s / (static_cast<double>(gc->width_cells) * gc->height_cells);
}

/// Publish one survey event on covmap's default input channel for its kind.
inline void publish_event(lcm::LCM &lcm, const Event &e) {
    switch (e.kind) {
    case Event::kNav:
        lcm.publish("NAV", &e.nav);
        break;
    case Event::kSonar:
        lcm.publish("SONAR", &e.sonar);
        break;
    case Event::kVehicle:
        lcm.publish("VEHICLE", &e.vehicle);
        break;
    case Event::kTrajectory:
        lcm.publish("NAV_TRAJECTORY", &e.traj);
        break;
    }
}

} // namespace covtest

#endif
