// covnav on real-sensor behaviour: the consistency monitor and its inflation
// factor, timeouts from the observed sensor periods, GPS only at the surface,
// recovery from a lock-out, and dives longer than the smoothing window.
#include <cmath>
#include <map>
#include <random>

#include "covnav/nis_monitor.hpp"
#include "covsim/sim_profiles.hpp"
#include "nav_scenario.hpp"

namespace cov::test {
namespace {

TEST(NisMonitor, ChiSquareQuantilesMatchTheTables) {
    // GIVEN the closed form for even degrees of freedom WHEN inverted
    // THEN it reproduces the published quantiles
    EXPECT_NEAR(nav::chi2_even_quantile(0.975, 1), 7.37776, 1e-4);
    EXPECT_NEAR(nav::chi2_even_quantile(0.025, 1), 0.0506356, 1e-6);
    EXPECT_NEAR(nav::chi2_even_quantile(0.025, 50), 74.2219, 1e-3);
    EXPECT_NEAR(nav::chi2_even_quantile(0.975, 50), 129.5612, 1e-3);
    EXPECT_NEAR(nav::chi2_even_cdf(nav::chi2_even_quantile(0.2, 15), 15), 0.2, 1e-9);
    // and at the configurable limits (nis_window + nis_prior_count ~ 2000 dof),
    // against Wilson-Hilferty, accurate to ~0.01 there
    EXPECT_NEAR(nav::chi2_even_quantile(0.5, 1001), 2001.33, 0.05);
    EXPECT_NEAR(nav::chi2_even_quantile(0.2, 1001), 1948.6, 0.2);
}

double chi2_2(std::mt19937_64 &g) {
    std::uniform_real_distribution<double> u(1e-300, 1.0);
    return -2.0 * std::log(u(g)); // chi2(2) is exponential with mean 2
}

TEST(NisMonitor, ConsistentFilterKeepsTheFactorNearOneAndNeverBelowOne) {
    // GIVEN a consistent filter's surfacing NIS (chi2(2) draws)
    nav::NisMonitor m({});
    std::mt19937_64 g(7);
    double sum = 0.0;
    const int n = 2000;
    for (int i = 0; i < n; i++) {
        // WHEN each is fed with the factor in use
        m.add(chi2_2(g) / m.factor(), m.factor());
        // THEN the factor never drops below 1 ...
        ASSERT_GE(m.factor(), 1.0);
        sum += m.factor();
    }
    // ... and the price of the upper bound is small on average
    std::printf("consistent filter: mean inflation factor %.3f over %d surfacings\n", sum / n, n);
    EXPECT_LT(sum / n, 1.6);
}

TEST(NisMonitor, OverconfidentFilterGetsAFactorThatCoversTheMismatch) {
    // GIVEN a filter whose predicted covariance is 10x too small
    nav::NisMonitor m({});
    std::mt19937_64 g(8);
    int covered = 0;
    for (int i = 0; i < 60; i++) {
        // WHEN the monitor's factor is applied to the following dives
        m.add(10.0 * chi2_2(g) / m.factor(), m.factor());
        covered += i >= 20 && m.factor() >= 5.0;
    }
    // THEN after a few surfacings the factor stays near the true mismatch
    EXPECT_GE(covered, 36) << "of 40 surfacings after the 20th";
    EXPECT_LE(m.factor(), 40.0);
}

TEST(NavAdapt, SlowDvlIsNotADropoutOnceItsPeriodIsKnown) {
    // GIVEN a DVL pinging every 3 s (a glider's) and the default 1 s timeout
    sim::SimParams sp;
    sp.seed = 31;
    sp.dvl_rate_hz = 1.0 / 3.0;
    sp.dvl_dropout_rate_per_s = 0.0;
    sp.gps_outlier_prob = 0.0;
    nav::NavParams np;
    ASSERT_LT(np.dvl_timeout_s, 3.0);
    // WHEN a track is run, and again with the timeout set for the rate by hand
    const RunResult r = run_scenario(sp, np, one_track());
    nav::NavParams hand = np;
    hand.dvl_timeout_s = 7.5;
    const RunResult h = run_scenario(sp, hand, one_track());
    // THEN no ping is taken for a dropout, the status says the data contradict
    // the configuration, and the filter is the one configured by hand
    EXPECT_EQ(r.counters.dvl_dropouts, 0);
    EXPECT_GT(r.counters.dvl_accepted, 40);
    EXPECT_NEAR(r.counters.dvl_period_s, 3.0, 0.05);
    EXPECT_TRUE(r.counters.dvl_rate_contradicts_config);
    EXPECT_FALSE(h.counters.dvl_rate_contradicts_config);
    ASSERT_EQ(r.steps.size(), h.steps.size());
    const auto &a = r.steps.back(), &b = h.steps.back();
    EXPECT_NEAR(a.P.trace(), b.P.trace(), 1e-9 * b.P.trace());
}

// A core initialised at the origin, at rest, heading north.
struct Origin {
    nav::NavCore core{nav::NavParams{}, GeoOrigin{}};
    int64_t t = 1700000000000000;
    GpsSample fix() const {
        GpsSample g;
        g.utime = t;
        g.lat_deg = GeoOrigin{}.lat_deg;
        g.lon_deg = GeoOrigin{}.lon_deg;
        g.h_std_m = 2.0;
        g.fix_quality = 1;
        return g;
    }
    void tick(double s) {
        t += static_cast<int64_t>(s * 1e6);
        core.add_heading({t, 0.0, -1.0});
        DvlSample d;
        d.utime = t;
        d.valid = true;
        core.add_dvl(d, nullptr);
    }
    Origin() {
        for (int i = 0; i < 3; i++) {
            tick(1.0);
            core.add_gps(fix(), nullptr);
        }
    }
};

TEST(NavAdapt, RefusedInputsNameTheirCheckAreCountedAndChangeNothing) {
    // GIVEN an initialised filter
    Origin o;
    ASSERT_TRUE(o.core.initialised());
    const nav::StateVec x = o.core.state();
    const nav::StateMat P = o.core.covariance();
    // WHEN a VEHICLE with an unknown mode, a NaN depth and a NaN heading arrive
    const VehicleSample v{o.t, VehicleEvent::kNone, static_cast<VehicleMode>(42), -1, 30.0, 1.0};
    const Input vi = o.core.add_vehicle(v);
    const Input di = o.core.add_depth({o.t + 1, std::nan(""), 0.05});
    const Input hi = o.core.add_heading({o.t + 1, std::nan(""), -1.0});
    // THEN each is refused with a static reason naming the check, counted, and
    // the state is unchanged: the 30 m "depth" of the refused VEHICLE does not
    // make the next fix a dived one
    EXPECT_FALSE(vi.accepted);
    EXPECT_STREQ(vi.reason, "unknown vehicle mode");
    EXPECT_STREQ(di.reason, nav::reject_str(nav::Reject::kNonFinite));
    EXPECT_STREQ(hi.reason, nav::reject_str(nav::Reject::kNonFinite));
    EXPECT_EQ(o.core.counters().vehicle_rejected, 1);
    EXPECT_EQ(o.core.counters().depth_rejected, 1);
    EXPECT_EQ(o.core.counters().heading_rejected, 1);
    EXPECT_EQ(o.core.state(), x);
    EXPECT_EQ(o.core.covariance(), P);
    EXPECT_FALSE(o.core.dived(o.t));
}

TEST(NavAdapt, GpsIsRefusedWhileDepthOrTheVehicleSaysDived) {
    // GIVEN an initialised filter on a vehicle that reports MODE_IDLE (no track)
    Origin o;
    ASSERT_TRUE(o.core.initialised());
    o.core.add_vehicle({o.t, VehicleEvent::kNone, VehicleMode::kIdle, -1, 0.0, 0.0});
    // WHEN a DEPTH of 2 m (deeper than gps_max_depth_m) precedes a fix
    o.tick(1.0);
    ASSERT_TRUE(o.core.add_depth({o.t, 2.0, 0.05}).accepted);
    const FixResult a = add_fix(o.core, o.fix());
    // THEN the fix is refused as taken while dived, reported, and counted
    EXPECT_FALSE(a.input.accepted);
    EXPECT_STREQ(a.input.reason, nav::reject_str(nav::Reject::kWhileDived));
    EXPECT_EQ(a.r.reason, nav::Reject::kWhileDived);
    EXPECT_EQ(a.r.outcome, nav::FixOutcome::kRefused);
    EXPECT_EQ(o.core.counters().gps_refused_dived, 1);
    // WHEN the depth comes back to 0.2 m THEN fixes are used again
    o.tick(1.0);
    o.core.add_depth({o.t, 0.2, 0.05});
    EXPECT_TRUE(add_fix(o.core, o.fix()).r.accepted);
    // WHEN the depth is stale and VEHICLE says IDLE at 3 m THEN refused
    o.tick(30.0);
    o.core.add_vehicle({o.t, VehicleEvent::kNone, VehicleMode::kIdle, -1, 3.0, 0.0});
    EXPECT_STREQ(o.core.add_gps(o.fix(), nullptr).reason,
                 nav::reject_str(nav::Reject::kWhileDived));
    // WHEN VEHICLE says ON_TRACK at the surface by depth THEN still refused
    o.tick(1.0);
    o.core.add_depth({o.t, 0.0, 0.05});
    o.core.add_vehicle({o.t, VehicleEvent::kNone, VehicleMode::kOnTrack, 1, 0.0, 0.0});
    EXPECT_STREQ(o.core.add_gps(o.fix(), nullptr).reason,
                 nav::reject_str(nav::Reject::kWhileDived));
    EXPECT_EQ(o.core.counters().gps_refused_dived, 3);
    // WHEN it surfaces THEN accepted
    o.tick(1.0);
    o.core.add_vehicle({o.t, VehicleEvent::kSurfaced, VehicleMode::kSurfaced, 1, 0.0, 0.0});
    EXPECT_TRUE(add_fix(o.core, o.fix()).r.accepted);
}

// Fixes after the first reset: (index of the reset in r.fixes, accepted after it).
size_t first_reset(const RunResult &r) {
    for (size_t i = 0; i < r.fixes.size(); i++)
        if (r.fixes[i].second.outcome == nav::FixOutcome::kReset)
            return i;
    return r.fixes.size();
}

// Windows published without samples (void) that end at utime (-1: at any time).
int void_windows_ending_at(const RunResult &r, int64_t utime) {
    int n = 0;
    for (const auto &w : r.windows)
        if (w.t.n_samples == 0 && !w.t.smoothed && w.samples.empty() &&
            (utime < 0 || w.t.window_end_utime == utime))
            n++;
    return n;
}

TEST(NavRecovery, LockedOutFilterResetsToGpsAndIsConsistentAgainWithinThreeFixes) {
    // GIVEN a receiver 300 m off during the first surfacing (the filter
    // initialises there), right afterwards
    sim::SimParams sp;
    sp.seed = 32;
    sp.gps_outlier_prob = 0.0;
    RunHooks hooks;
    hooks.gps_mutate = [](GpsSample *g, int surfacing) {
        if (surfacing == 0)
            g->lon_deg += 300.0 / (111320.0 * std::cos(deg2rad(g->lat_deg)));
    };
    auto tracks = sim::lawnmower_tracks(sp);
    tracks.resize(3);
    // WHEN the vehicle surfaces after the first track with a good receiver
    const RunResult r = run_scenario(sp, nav::NavParams{}, tracks, hooks);
    // THEN reset_fixes agreeing gated fixes reset it, once
    const size_t k = first_reset(r);
    ASSERT_LT(k, r.fixes.size()) << "no reset";
    EXPECT_EQ(r.counters.resets, 1);
    for (size_t i = k - 2; i < k; i++)
        EXPECT_EQ(r.fixes[i].second.outcome, nav::FixOutcome::kGated);
    // ... the window that holds the jump is published void (no samples), so
    // the map folds none of its looks; the windows before it are not
    EXPECT_EQ(void_windows_ending_at(r, r.fixes[k].first.utime), 1);
    EXPECT_EQ(void_windows_ending_at(r, -1), 1);
    // ... and every fix from the third after the reset on passes the gate,
    // the next surfacing inside the 95 % band
    int gated_after = 0, surf_after = 0, surf_in = 0;
    for (size_t i = k + 3; i < r.fixes.size(); i++) {
        const nav::GpsResult &g = r.fixes[i].second;
        gated_after += g.outcome == nav::FixOutcome::kGated;
        if (g.surfacing && g.accepted) {
            surf_after++;
            surf_in += g.nis <= nav::kChi2Dof2Hi;
        }
    }
    EXPECT_EQ(gated_after, 0);
    EXPECT_GE(surf_after, 1);
    EXPECT_EQ(surf_in, surf_after);
}

TEST(NavRecovery, AReceiverJumpAlongTheLegIsAPositionFaultNotAScaleError) {
    // GIVEN a receiver 150 m north during the second surfacing, at the end of a
    // north-south leg of 200 m (read as calibration: a DVL scale of 0.25 or 1.75)
    sim::SimParams sp;
    sp.seed = 32;
    sp.gps_outlier_prob = 0.0;
    RunHooks hooks;
    hooks.gps_mutate = [](GpsSample *g, int surfacing) {
        if (surfacing == 1)
            g->lat_deg += 150.0 / 111132.0;
    };
    auto tracks = sim::lawnmower_tracks(sp);
    tracks.resize(4);
    // WHEN the filter resets to it and back
    const RunResult r = run_scenario(sp, nav::NavParams{}, tracks, hooks);
    // THEN no reset changes the DVL scale estimate (the old rule pinned it at
    // its 3-sigma clamp, 0.7 or 1.3, with a variance of ~0.6)
    double before = 1.0;
    int resets = 0;
    for (const auto &g : r.gps) {
        if (g.r.outcome == nav::FixOutcome::kReset) {
            ++resets;
            EXPECT_NEAR(g.state_after(nav::kScale), before, 0.01) << "reset " << resets;
        }
        before = g.state_after(nav::kScale);
    }
    EXPECT_GE(resets, 1);
    EXPECT_LE(resets, 2);
}

TEST(NavRecovery, AnOutlierAmongTheAgreeingFixesDoesNotRestartTheCount) {
    // GIVEN a receiver 300 m off during the first surfacing (the filter
    // initialises there), and at the next surfacing, whose fixes are good, the
    // second fix a 120 m multipath outlier
    sim::SimParams sp;
    sp.seed = 32;
    sp.gps_outlier_prob = 0.0;
    RunHooks hooks;
    int in_second = 0;
    hooks.gps_mutate = [&in_second](GpsSample *g, int surfacing) {
        const double m_per_deg_lon = 111320.0 * std::cos(deg2rad(g->lat_deg));
        if (surfacing == 0)
            g->lon_deg += 300.0 / m_per_deg_lon;
        if (surfacing == 1 && in_second++ == 1)
            g->lat_deg += 120.0 / 111320.0;
    };
    auto tracks = sim::lawnmower_tracks(sp);
    tracks.resize(3);
    // WHEN the vehicle surfaces after the first track
    const RunResult r = run_scenario(sp, nav::NavParams{}, tracks, hooks);
    // THEN it resets at the fourth gated fix, on three that agree: the outlier
    // is passed over (counting it afresh would reset at the fifth)
    const size_t k = first_reset(r);
    ASSERT_LT(k, r.fixes.size()) << "no reset";
    ASSERT_GE(k, 3u);
    for (size_t i = k - 3; i < k; i++)
        EXPECT_EQ(r.fixes[i].second.outcome, nav::FixOutcome::kGated) << "fix " << i;
    EXPECT_NE(r.fixes[k - 4].second.outcome, nav::FixOutcome::kGated);
    EXPECT_EQ(r.counters.resets, 1);
    // ... on the good receiver: the fix after the reset is accepted
    ASSERT_LT(k + 1, r.fixes.size());
    EXPECT_EQ(r.fixes[k + 1].second.outcome, nav::FixOutcome::kAccepted);
}

TEST(NavRecovery, ThirtyDegreeCompassStepIsRecalibratedAtTheResetAndConsistentAfter) {
    // GIVEN a compass whose error steps by 30 deg halfway through the second track
    sim::SimParams sp;
    sp.seed = 33;
    sp.gps_outlier_prob = 0.0;
    auto tracks = sim::lawnmower_tracks(sp);
    tracks.resize(4);
    const RunResult clean = run_scenario(sp, nav::NavParams{}, tracks);
    int64_t t_step = 0; // one minute into the second track
    for (const auto &f : clean.fixes)
        if (f.second.surfacing && t_step == 0)
            t_step = f.first.utime + 60 * 1000000LL + static_cast<int64_t>(sp.surface_time_s * 1e6);
    ASSERT_GT(t_step, 0);
    RunHooks hooks;
    hooks.heading_mutate = [t_step](HeadingSample *h) {
        if (h->utime >= t_step)
            h->heading_rad = wrap_pi(h->heading_rad + deg2rad(30.0));
    };
    // WHEN the tracks are run
    const RunResult r = run_scenario(sp, nav::NavParams{}, tracks, hooks);
    // THEN the surfacing after the step resets (its fixes disagree with the
    // filter); no surfacing after it is overconfident (above the 95 % band),
    // and from the second one on they are inside the band
    const size_t k = first_reset(r);
    ASSERT_LT(k, r.fixes.size()) << "no reset";
    std::vector<double> nis;
    for (size_t i = k + 1; i < r.fixes.size(); i++) {
        const nav::GpsResult &g = r.fixes[i].second;
        if (g.surfacing && g.accepted)
            nis.push_back(g.nis);
    }
    ASSERT_GE(nis.size(), 2u);
    for (size_t i = 0; i < nis.size(); i++) {
        std::printf("surfacing %zu after the reset: NIS %.3f\n", i + 1, nis[i]);
        EXPECT_LE(nis[i], nav::kChi2Dof2Hi);
        if (i >= 1) {
            EXPECT_GE(nis[i], nav::kChi2Dof2Lo);
        }
    }
    // ... and the heading error estimate has followed the step
    const double err = total_heading_error(r.final_state, r.final_truth.heading_rad);
    EXPECT_NEAR(rad2deg(wrap_pi(err - r.final_truth.compass_bias_rad)), 30.0, 3.0);
    // ... and the window that holds the step is published void: its swaths
    // lay up to 30 deg off where the filter put them
    EXPECT_EQ(void_windows_ending_at(r, r.fixes[k].first.utime), 1);
    EXPECT_EQ(void_windows_ending_at(r, -1), r.counters.resets);
}

TEST(NavWindow, DiveLongerThanTheWindowIsMergedNotCutAndSmoothsTheSame) {
    // GIVEN a 64-step window and a 200 m dive of about 670 filter steps
    sim::SimParams sp;
    sp.seed = 34;
    sp.gps_outlier_prob = 0.0;
    nav::NavParams small;
    small.window_capacity = 64;
    nav::NavParams big;
    big.window_capacity = 1 << 14;
    // WHEN the same dive runs through both
    const RunResult a = run_scenario(sp, small, one_track());
    const RunResult b = run_scenario(sp, big, one_track());
    // THEN the small one merged steps instead of dropping any: its window
    // starts where the big one's does, and at every sample they share the
    // smoothed poses and covariances agree to round-off
    EXPECT_GT(a.counters.window_merges, 0);
    EXPECT_EQ(b.counters.window_merges, 0);
    const WindowRecord &wa = a.windows.back(), &wb = b.windows.back();
    ASSERT_EQ(wa.t.window_id, wb.t.window_id);
    EXPECT_EQ(wa.t.window_start_utime, wb.t.window_start_utime);
    std::map<int64_t, const nav::PoseSample *> at;
    for (const auto &p : wb.samples)
        at[p.utime] = &p;
    int shared = 0;
    for (const auto &p : wa.samples) {
        auto it = at.find(p.utime);
        if (it == at.end())
            continue;
        shared++;
        EXPECT_NEAR(p.x_m, it->second->x_m, 1e-6);
        EXPECT_NEAR(p.y_m, it->second->y_m, 1e-6);
        for (int i = 0; i < 4; i++)
            EXPECT_NEAR(p.pos_cov[i], it->second->pos_cov[i], 1e-6 * (1 + it->second->pos_cov[0]));
    }
    EXPECT_GE(shared, 20);
    EXPECT_LT(wa.samples.size(), wb.samples.size());
}

// A filter told its DVL scale is known to 0.1 % and its heading error does not
// wander, on a vehicle whose scale is 6 % off and whose compass drifts: `legs`
// lawnmower legs, an open window re-published at most every republish_s.
RunResult run_overconfident(int legs, double republish_s) {
    sim::SimParams sp;
    sp.seed = 35;
    sp.gps_outlier_prob = 0.0;
    sp.dvl_scale = 1.06;
    sp.compass_bias_var_std_rad = deg2rad(3.0);
    nav::NavParams np;
    np.init_scale_std = 0.001;
    np.init_bias_std_rad = deg2rad(0.2);
    np.init_deviation_std_rad = 0.0;
    np.bias_rw_rad_per_sqrt_s = 1e-7;
    np.window_republish_s = republish_s;
    auto tracks = sim::lawnmower_tracks(sp);
    tracks.resize(static_cast<size_t>(legs));
    return run_scenario(sp, np, tracks);
}

TEST(NavAdapt, OverconfidentConfigurationIsInflatedFromTheSurfacings) {
    // GIVEN the overconfident configuration WHEN the lawnmower runs 8 legs
    const RunResult r = run_overconfident(8, nav::NavParams{}.window_republish_s);
    // THEN the factor rises above 1 and the NIS of the later surfacings falls
    std::vector<double> nis;
    double factor = 1.0;
    for (const auto &f : r.fixes)
        if (f.second.surfacing) {
            nis.push_back(f.second.nis);
            factor = f.second.inflation;
        }
    ASSERT_GE(nis.size(), 6u);
    std::printf("surfacing NIS:");
    for (double v : nis)
        std::printf(" %.2f", v);
    std::printf("; final inflation factor %.2f\n", factor);
    EXPECT_GT(factor, 1.5);
    const double first = (nis[0] + nis[1] + nis[2]) / 3.0;
    const double last = (nis[nis.size() - 1] + nis[nis.size() - 2] + nis[nis.size() - 3]) / 3.0;
    EXPECT_LT(last, first);
}

// The overconfident configuration above, its windows grouped by window_id in
// the order they were published.
std::map<int64_t, std::vector<const WindowRecord *>> overconfident_windows(const RunResult &r) {
    std::map<int64_t, std::vector<const WindowRecord *>> by_id;
    for (const auto &w : r.windows)
        if (w.t.n_samples > 0)
            by_id[w.t.window_id].push_back(&w);
    return by_id;
}

// Position variance (trace) of the sample at utime, or -1.
double pos_var_at(const WindowRecord &w, int64_t utime) {
    for (const auto &p : w.samples)
        if (p.utime == utime)
            return p.pos_cov[0] + p.pos_cov[3];
    return -1.0;
}

// Every window covnav publishes, in order.
struct WindowSink : nav::NavSink {
    std::vector<WindowRecord> windows;
    void on_trajectory(const nav::Trajectory &t) override {
        WindowRecord w;
        w.t = t;
        w.samples.assign(t.samples, t.samples + t.n_samples);
        w.t.samples = nullptr;
        windows.push_back(w);
    }
};

TEST(NavAdapt, EveryRepublicationOfAWindowKeepsTheInflationItsSurfacingRevealed) {
    // GIVEN a filter that dead-reckons north at 1.5 m/s for 400 s after a fix,
    // re-publishing its window at every fix
    nav::NavParams np;
    np.window_republish_s = 0.0;
    nav::NavCore core(np, GeoOrigin{});
    const LocalFrame frame(GeoOrigin{});
    WindowSink sink;
    int64_t t = 1700000000000000;
    auto fix_at = [&](double x, double y) {
        GpsSample g;
        g.utime = t;
        frame.to_geodetic(x, y, &g.lat_deg, &g.lon_deg);
        g.h_std_m = 2.0;
        g.fix_quality = 1;
        core.add_gps(g, &sink);
    };
    auto dive = [&](double s) {
        for (int k = 0; k < static_cast<int>(s); k++) {
            t += 1000000;
            core.add_heading({t, 0.0, -1.0});
            DvlSample d;
            d.utime = t;
            d.valid = true;
            d.forward_mps = 1.5;
            core.add_dvl(d, &sink);
        }
    };
    for (int i = 0; i < 3; i++) {
        dive(1.0);
        fix_at(0.0, 0.0);
    }
    dive(400.0);
    // WHEN the surfacing's first fix lies 3 sigma off (NIS 9, inside the gate),
    // which raises the inflation factor, and a second fix follows 1 s later
    const nav::NavEstimate e = core.estimate();
    const double s_east = e.P(nav::kX, nav::kX) + 4.0;
    const double factor_before = core.inflation();
    fix_at(e.x(nav::kX) + 3.0 * std::sqrt(s_east), e.x(nav::kY));
    const double factor_after = core.inflation();
    const WindowRecord first = sink.windows.back();
    dive(1.0);
    fix_at(e.x(nav::kX) + 3.0 * std::sqrt(s_east), e.x(nav::kY) + 1.5);
    const WindowRecord &second = sink.windows.back();
    ASSERT_EQ(first.t.window_id, second.t.window_id);
    ASSERT_GT(second.t.utime, first.t.utime);
    const int64_t mid = first.samples[first.samples.size() / 2].utime;
    const double a = pos_var_at(first, mid), b = pos_var_at(second, mid);
    std::printf("factor %.2f -> %.2f; mid-dive variance %.1f m2 at the first fix, %.1f at the "
                "second\n",
                factor_before, factor_after, a, b);
    ASSERT_GT(factor_after, 1.5 * factor_before);
    // THEN the second publication keeps the factor on the dive: one more fix
    // at the end shrinks the mid-dive variance a little, not by the factor
    // (dropping it folded the dive with a variance factor_after times smaller:
    // 0.34 a here)
    EXPECT_GT(b, 0.7 * a);
    EXPECT_LE(b, a);
}

TEST(NavAdapt, AWindowIsRepublishedAtMostEveryRepublishIntervalAndItsLastFixIsPublished) {
    // GIVEN the same missions, re-publishing every fix and every 10 s
    const RunResult every = run_overconfident(6, 0.0), throttled = run_overconfident(6, 10.0);
    const auto a = overconfident_windows(every), b = overconfident_windows(throttled);
    ASSERT_EQ(a.size(), b.size());
    size_t pubs_a = 0, pubs_b = 0;
    for (const auto &[id, pubs] : a) {
        const auto &q = b.at(id);
        pubs_a += pubs.size();
        pubs_b += q.size();
        // THEN the first publication after the dive, and the last one (the
        // window at its latest fix, published when the interval had passed),
        // are those of the every-fix run
        // (the mission may end within the final window's interval)
        const bool final_window = id == a.rbegin()->first;
        std::vector<std::pair<const WindowRecord *, const WindowRecord *>> same = {
            {pubs.front(), q.front()}};
        if (!final_window)
            same.emplace_back(pubs.back(), q.back());
        for (const auto &[x, y] : same) {
            EXPECT_EQ(x->t.utime, y->t.utime) << "window " << id;
            ASSERT_EQ(x->samples.size(), y->samples.size());
            for (size_t k = 0; k < x->samples.size(); k++)
                EXPECT_EQ(x->samples[k].pos_cov[0], y->samples[k].pos_cov[0]);
        }
    }
    std::printf("publications: every fix %zu, every 10 s %zu\n", pubs_a, pubs_b);
    EXPECT_LT(pubs_b * 3, pubs_a);
}

} // namespace
} // namespace cov::test

namespace cov::test {
namespace {

struct ProfileStats {
    int surfacings = 0, in_band = 0, above_band = 0, windows = 0, windows_in_band = 0;
    double nis_sum = 0, nees_sum = 0;
};

// Surfacing NIS and mid-window smoothed NEES of `seeds` runs of `legs` lawnmower legs.
ProfileStats profile_stats(const char *profile, int seeds, int legs) {
    ProfileStats st;
    for (int k = 0; k < seeds; k++) {
        sim::SimParams sp;
        EXPECT_TRUE(sim::profile_params(profile, &sp));
        sp.seed = 500 + static_cast<uint64_t>(k);
        auto tracks = sim::lawnmower_tracks(sp);
        tracks.resize(static_cast<size_t>(legs));
        const RunResult r = run_scenario(sp, nav::NavParams{}, tracks);
        for (const auto &f : r.fixes) {
            if (!f.second.surfacing || f.second.outcome != nav::FixOutcome::kAccepted)
                continue;
            st.surfacings++;
            st.nis_sum += f.second.nis;
            st.in_band += f.second.nis >= nav::kChi2Dof2Lo && f.second.nis <= nav::kChi2Dof2Hi;
            st.above_band += f.second.nis > nav::kChi2Dof2Hi;
        }
        // the last publication of each window, NEES at its middle sample
        std::map<int64_t, const WindowRecord *> last;
        for (const auto &w : r.windows)
            last[w.t.window_id] = &w;
        for (const auto &kv : last) {
            const auto &s = kv.second->samples;
            if (s.size() < 10)
                continue;
            const nav::PoseSample &p = s[s.size() / 2];
            auto it = r.truth_at.lower_bound(p.utime);
            if (it == r.truth_at.end())
                continue;
            Eigen::Matrix2d P;
            P << p.pos_cov[0], p.pos_cov[1], p.pos_cov[2], p.pos_cov[3];
            const double e =
                nees2(Eigen::Vector2d(p.x_m, p.y_m), P, it->second.x_m, it->second.y_m);
            st.windows++;
            st.nees_sum += e;
            st.windows_in_band += e >= nav::kChi2Dof2Lo && e <= nav::kChi2Dof2Hi;
        }
    }
    std::printf("%s: %d surfacings, mean NIS %.2f, %d in the 95 %% band, %d above; %d windows, "
                "mean mid-window NEES %.2f, %d in band\n",
                profile, st.surfacings, st.nis_sum / std::max(1, st.surfacings), st.in_band,
                st.above_band, st.windows, st.nees_sum / std::max(1, st.windows),
                st.windows_in_band);
    return st;
}

// GIVEN each simulator profile's sensor errors, seeded WHEN the default [nav]
// filter runs a few lawnmower legs THEN the surfacings' NIS is not overconfident
// (mean at most the band's 3, at most 10 % above the band) and not useless
// (mean at least 0.3), and the smoothed windows' NEES likewise.
void expect_consistent(const ProfileStats &st) {
    ASSERT_GE(st.surfacings, 9);
    const double nis = st.nis_sum / st.surfacings, nees = st.nees_sum / std::max(1, st.windows);
    EXPECT_LE(nis, 3.0);
    EXPECT_GE(nis, 0.3);
    EXPECT_LE(st.above_band, st.surfacings / 10);
    EXPECT_GE(st.windows, 10);
    EXPECT_LE(nees, 3.0);
}

TEST(NavProfiles, LowCostAuvSurfacingsAreConsistent) {
    expect_consistent(profile_stats("low-cost-auv", 6, 4));
}

TEST(NavProfiles, GliderSurfacingsAreConsistent) {
    expect_consistent(profile_stats("glider", 3, 4));
}

TEST(NavProfiles, DefaultSurfacingsAreConsistent) {
    expect_consistent(profile_stats("default", 6, 4));
}

TEST(NavProfiles, GliderSurfaceDriftWithoutBottomLockIsTrackedNotReset) {
    // GIVEN the glider profile with no bottom lock at the surface (the DVL is
    // out of range there, so the helm model and the current state carry the
    // estimate), long surface intervals with a surface transit, and legs that
    // alternate north and south, so that the simulated current (its part to
    // starboard of the track) changes by 0.24 m/s between a dive and the next
    // surfacing
    sim::SimParams sp;
    ASSERT_TRUE(sim::profile_params("glider", &sp));
    sp.seed = 610;
    sp.dvl_surface_lock_prob = 0.0;
    sp.surface_time_s = 600.0;
    sp.surface_time_max_s = 900.0;
    sp.gps_outlier_prob = 0.0;
    auto tracks = sim::lawnmower_tracks(sp);
    tracks.resize(3);
    // WHEN the default filter runs, fed 1 Hz GPS through every surface interval
    const RunResult r = run_scenario(sp, nav::NavParams{}, tracks);
    // THEN the drift is learned from the fixes (the current is a state): no
    // fix is lost to a reset, and the gate refuses fewer than 0.5 % of them
    // (9 of 4493 here; with the current state frozen at its dived value,
    // current_rw and current_change 0, 40 of 4462: a drift treated as known
    // piles up innovations against the filter's 0.5 m 1-sigma)
    int accepted = 0, gated = 0;
    for (const auto &f : r.fixes) {
        accepted += f.second.outcome == nav::FixOutcome::kAccepted;
        gated += f.second.outcome == nav::FixOutcome::kGated;
    }
    std::printf("glider surface drift: %d fixes accepted, %d gated, %d resets\n", accepted, gated,
                static_cast<int>(r.counters.resets));
    ASSERT_GT(accepted, 1000);
    EXPECT_EQ(r.counters.resets, 0);
    EXPECT_LT(gated, accepted / 200);
}

} // namespace
} // namespace cov::test
