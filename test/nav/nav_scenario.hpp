// nav_scenario.hpp - runs the seeded simulator and the navigation core together
// in-process on the simulator's virtual clock, recording truth, filtered and
// smoothed estimates for the tests.
#ifndef COV_TEST_NAV_SCENARIO_HPP
#define COV_TEST_NAV_SCENARIO_HPP

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <functional>
#include <map>
#include <vector>

#include "covnav/nav_core.hpp"
#include "covsim/sim_core.hpp"

namespace cov::test {

struct StepRecord {
    int64_t utime = 0;
    TruthSample truth;
    Eigen::Vector2d x = Eigen::Vector2d::Zero(); // filtered position
    Eigen::Matrix2d P = Eigen::Matrix2d::Zero(); // filtered position covariance
    nav::StateVec state = nav::StateVec::Zero();
    nav::StateMat cov = nav::StateMat::Zero();
    bool dived = false;
    bool dropout = false;
};

struct WindowRecord {
    nav::Trajectory t;
    std::vector<nav::PoseSample> samples;
};

struct GpsRecord {
    GpsSample g;
    bool outlier = false;
    nav::GpsResult r;
    nav::StateVec state_after = nav::StateVec::Zero();
    TruthSample truth;
};

struct RunResult {
    std::vector<StepRecord> steps;
    std::vector<WindowRecord> windows;
    std::vector<GpsRecord> gps;
    std::vector<std::pair<GpsSample, nav::GpsResult>> fixes; ///< every on_fix
    std::vector<nav::NavEstimate> nav_out;
    nav::NavCounters counters;
    sim::SimCounters sim_counters;
    std::map<int64_t, TruthSample> truth_at; // truth at each DVL time
    nav::StateVec final_state = nav::StateVec::Zero();
    TruthSample final_truth;
};

/** The filter's whole heading error b0 + b1 cos psi + b2 sin psi at compass heading psi_c. */
inline double total_heading_error(const nav::StateVec &x, double psi_c) {
    return x(nav::kBias) + x(nav::kDevCos) * std::cos(psi_c) + x(nav::kDevSin) * std::sin(psi_c);
}

/** Optional hooks: filter the GPS fed to the core (return false to drop). */
struct RunHooks {
    std::function<bool(const GpsSample &, bool outlier, int surfacing)> gps_filter;
    std::function<void(GpsSample *, int surfacing)> gps_mutate; ///< a faulty receiver
    std::function<void(HeadingSample *)> heading_mutate;        ///< a faulty compass
    std::function<void(DvlSample *)> dvl_mutate;                ///< a faulty DVL
    std::function<void(VehicleSample *)> vehicle_mutate;        ///< a different helm
};

/** Runs `tracks` in order (the next one is commanded when the sim is idle). */
inline RunResult run_scenario(const sim::SimParams &sp, const nav::NavParams &np,
                              const std::vector<TrackCommand> &tracks, RunHooks hooks = {}) {
    struct Sink : sim::SimSink, nav::NavSink {
        nav::NavCore *core = nullptr;
        sim::Sim *sim = nullptr;
        RunResult *out = nullptr;
        RunHooks *hooks = nullptr;
        int surfacing = 0;
        bool dived = false;
        nav::GpsResult last_fix; // what on_fix reported during the current add_gps
        bool have_fix = false;
        void on_heading(const HeadingSample &h0) override {
            HeadingSample h = h0;
            if (hooks->heading_mutate)
                hooks->heading_mutate(&h);
            core->add_heading(h);
        }
        void on_dvl(const DvlSample &d0) override {
            DvlSample d = d0;
            if (hooks->dvl_mutate)
                hooks->dvl_mutate(&d);
            const int64_t used0 = core->counters().dvl_accepted + core->counters().dvl_dropouts;
            core->add_dvl(d, this);
            const TruthSample t = sim->truth();
            out->truth_at[d.utime] = t;
            if (!core->initialised() ||
                core->counters().dvl_accepted + core->counters().dvl_dropouts == used0)
                return; // refused, or held before the filter runs
            StepRecord s;
            s.utime = d.utime;
            s.truth = t;
            s.state = core->state();
            s.cov = core->covariance();
            s.x = s.state.head<2>();
            s.P = s.cov.block<2, 2>(0, 0);
            s.dived = dived;
            s.dropout = !d.valid;
            out->steps.push_back(s);
        }
        void on_depth(const DepthSample &d) override { core->add_depth(d); }
        void on_vehicle(const VehicleSample &v) override {
            if (v.event == VehicleEvent::kSurfaced)
                ++surfacing;
            dived = v.mode == VehicleMode::kOnTrack;
            VehicleSample m = v;
            if (hooks->vehicle_mutate)
                hooks->vehicle_mutate(&m);
            core->add_vehicle(m);
        }
        void on_gps(const GpsSample &g0, bool outlier) override {
            if (hooks->gps_filter && !hooks->gps_filter(g0, outlier, surfacing))
                return;
            GpsSample g = g0;
            if (hooks->gps_mutate)
                hooks->gps_mutate(&g, surfacing);
            GpsRecord rec;
            rec.g = g;
            rec.outlier = outlier;
            have_fix = false;
            const Input in = core->add_gps(g, this);
            rec.r = have_fix ? last_fix : nav::GpsResult{};
            (void)in; // refused fixes keep the default (not accepted) result
            rec.state_after = core->state();
            rec.truth = sim->truth();
            out->gps.push_back(rec);
        }
        void on_nav(const nav::NavEstimate &e) override { out->nav_out.push_back(e); }
        void on_fix(const GpsSample &g, const nav::GpsResult &r) override {
            last_fix = r;
            have_fix = true;
            out->fixes.push_back({g, r});
        }
        void on_trajectory(const nav::Trajectory &t) override {
            WindowRecord w;
            w.t = t;
            w.samples.assign(t.samples, t.samples + t.n_samples);
            w.t.samples = nullptr;
            out->windows.push_back(w);
        }
    };
    RunResult out;
    sim::Sim s(sp);
    nav::NavCore core(np, sp.origin);
    Sink sink;
    sink.core = &core;
    sink.sim = &s;
    sink.out = &out;
    sink.hooks = &hooks;
    size_t next = 0;
    const int64_t step = 100000; // command check every 0.1 s of sim time
    const int64_t limit = sp.start_utime + int64_t(20000) * 1000000;
    while (s.utime() < limit) {
        if (s.idle()) {
            if (next == tracks.size())
                break;
            s.command_track(tracks[next++]);
        }
        s.step_to(s.utime() + step, sink);
    }
    out.counters = core.counters();
    out.sim_counters = s.counters();
    out.final_state = core.state();
    out.final_truth = s.truth();
    return out;
}

/** Feeds one fix and returns the outcome NavCore reported through on_fix, with
 *  the verdict; a fix refused before on_fix keeps a default (not accepted) result. */
struct FixResult {
    Input input;
    nav::GpsResult r;
};
inline FixResult add_fix(nav::NavCore &core, const GpsSample &g) {
    struct Catch : nav::NavSink {
        FixResult *o = nullptr;
        void on_fix(const GpsSample &, const nav::GpsResult &r) override { o->r = r; }
    } c;
    FixResult o;
    c.o = &o;
    o.input = core.add_gps(g, &c);
    return o;
}

/** A single 200 m northbound track from the origin (the paper's track length). */
inline std::vector<TrackCommand> one_track(double length_m = 200.0) {
    TrackCommand t;
    t.track_id = 0;
    t.end_y_m = length_m;
    t.reason = "test";
    return {t};
}

/** Position NEES (2 dof) of estimate x with covariance P against truth. */
inline double nees2(const Eigen::Vector2d &x, const Eigen::Matrix2d &P, double tx, double ty) {
    const Eigen::Vector2d e(x(0) - tx, x(1) - ty);
    return e.dot(P.ldlt().solve(e));
}

/** Covariance symmetric positive definite, with a message saying what broke. */
inline testing::AssertionResult IsSpd(const nav::StateMat &P) {
    if (!P.allFinite())
        return testing::AssertionFailure() << "covariance has non-finite entries";
    if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + P.cwiseAbs().maxCoeff()))
        return testing::AssertionFailure() << "covariance not symmetric";
    Eigen::SelfAdjointEigenSolver<nav::StateMat> es(P);
    if (es.eigenvalues().minCoeff() <= 0.0)
        return testing::AssertionFailure() << "covariance not positive definite, min eigenvalue "
                                           << es.eigenvalues().minCoeff();
    return testing::AssertionSuccess();
}

} // namespace cov::test

#endif // COV_TEST_NAV_SCENARIO_HPP
