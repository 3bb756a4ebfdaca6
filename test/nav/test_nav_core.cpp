// Navigation core behaviour: straight track, turn, dropouts, outliers, bad input.
#include <cmath>
#include <limits>

#include "covnav/nav_report.hpp"
#include "nav_scenario.hpp"

namespace cov::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(NavCore, StraightTrackTracksTruthWithinThreeSigma) {
    // GIVEN the default simulator (3 deg compass bias, 0.5 % DVL scale error, currents)
    sim::SimParams sp;
    sp.seed = 7;
    sp.gps_outlier_prob = 0.0;
    // WHEN the vehicle runs one 200 m track with fixes at both ends
    const RunResult r = run_scenario(sp, nav::NavParams{}, one_track());
    // THEN every filtered position is within 3.5 sigma (2-dof NEES < 12.25 ~ 99.8 %),
    // the covariance stays SPD, and smoothed windows were published
    ASSERT_FALSE(r.steps.empty());
    int outside = 0;
    for (const auto &s : r.steps) {
        ASSERT_TRUE(IsSpd(s.cov));
        outside += nees2(s.x, s.P, s.truth.x_m, s.truth.y_m) > 12.25;
    }
    EXPECT_LT(outside, static_cast<int>(r.steps.size() / 50));
    EXPECT_GE(r.windows.size(), 2u);
    EXPECT_GT(r.counters.gps_accepted, 10);
    EXPECT_EQ(r.counters.gps_rejected, 0);
    EXPECT_LT(
        std::hypot(r.final_state(0) - r.final_truth.x_m, r.final_state(1) - r.final_truth.y_m),
        4.0);
}

TEST(NavCore, UncertaintyGrowsWhileDivedAndCollapsesAtTheFix) {
    // GIVEN one track WHEN dived THEN position variance grows monotonically
    sim::SimParams sp;
    sp.seed = 8;
    sp.dvl_dropout_rate_per_s = 0.0;
    const RunResult r = run_scenario(sp, nav::NavParams{}, one_track());
    double prev = 0.0;
    double peak = 0.0;
    for (const auto &s : r.steps) {
        if (!s.dived)
            continue;
        const double tr = s.P.trace();
        EXPECT_GE(tr, prev - 1e-9);
        prev = tr;
        peak = std::max(peak, tr);
    }
    // AND after the end-of-track fixes it is back to GPS level
    EXPECT_GT(peak, 25.0);
    EXPECT_LT(r.steps.back().P.trace(), 8.0);
}

TEST(NavCore, TurnBetweenLegsStaysConsistent) {
    // GIVEN two lawnmower legs (a 180 deg turn while transiting on the surface)
    sim::SimParams sp;
    sp.seed = 9;
    sp.gps_outlier_prob = 0.0;
    auto tracks = sim::lawnmower_tracks(sp);
    tracks.resize(2);
    // WHEN both legs are run
    const RunResult r = run_scenario(sp, nav::NavParams{}, tracks);
    // THEN the heading estimate follows the turn, and positions stay within 3.5 sigma
    double max_nees = 0.0, max_head_err = 0.0;
    for (const auto &s : r.steps) {
        max_nees = std::max(max_nees, nees2(s.x, s.P, s.truth.x_m, s.truth.y_m));
    }
    for (const auto &e : r.nav_out) {
        auto it = r.truth_at.find(e.utime);
        if (it == r.truth_at.end())
            continue;
        max_head_err =
            std::max(max_head_err, std::fabs(wrap_pi(e.heading_rad - it->second.heading_rad)));
    }
    EXPECT_LT(max_nees, 16.0);
    EXPECT_LT(rad2deg(max_head_err), 6.0);
    EXPECT_EQ(r.sim_counters.tracks_completed, 2);
    EXPECT_GE(r.windows.back().t.window_id, 2);
}

TEST(NavCore, DvlDropoutsAreCountedAndStayConsistent) {
    // GIVEN frequent, long DVL dropouts in the simulator
    sim::SimParams sp;
    sp.seed = 10;
    sp.dvl_dropout_rate_per_s = 0.05;
    sp.dvl_dropout_mean_s = 8.0;
    // WHEN a track is run
    const RunResult r = run_scenario(sp, nav::NavParams{}, one_track());
    // THEN dropouts are counted and the truth stays inside 4 sigma throughout
    EXPECT_GT(r.counters.dvl_dropouts, 20);
    int n_drop = 0;
    for (const auto &s : r.steps) {
        n_drop += s.dropout;
        EXPECT_LT(nees2(s.x, s.P, s.truth.x_m, s.truth.y_m), 16.0);
    }
    EXPECT_GT(n_drop, 20);
}

TEST(NavCore, DvlDropoutWithoutTheHelmsSpeedInflatesUncertainty) {
    // GIVEN two filters fed the same simulated inputs, no simulated dropouts, and
    // a helm that reports no speed (so a dropout holds the last velocity; the
    // helm model is ADropoutFollowsTheHelmsSpeedAndAWorldFixedCurrent)
    sim::SimParams sp;
    sp.seed = 15;
    sp.dvl_dropout_rate_per_s = 0.0;
    struct Two : sim::SimSink {
        nav::NavCore a{nav::NavParams{}, GeoOrigin{}}, b{nav::NavParams{}, GeoOrigin{}};
        int64_t drop_from = 0, drop_to = 0;
        void on_heading(const HeadingSample &h) override {
            a.add_heading(h);
            b.add_heading(h);
        }
        void on_vehicle(const VehicleSample &v0) override {
            VehicleSample v = v0;
            v.speed_mps = 0.0;
            a.add_vehicle(v);
            b.add_vehicle(v);
        }
        void on_gps(const GpsSample &g, bool) override {
            a.add_gps(g, nullptr);
            b.add_gps(g, nullptr);
        }
        void on_dvl(const DvlSample &d) override {
            a.add_dvl(d, nullptr);
            DvlSample lost = d;
            if (d.utime >= drop_from && d.utime < drop_to)
                lost.valid = false; // b: 10 s dropout
            b.add_dvl(lost, nullptr);
        }
    } two;
    sim::Sim s(sp);
    s.command_track(one_track()[0]);
    two.drop_from = sp.start_utime + 60 * 1000000LL;
    two.drop_to = two.drop_from + 10 * 1000000LL;
    // WHEN filter b loses the DVL for 10 s mid-track
    s.step_to(two.drop_to - 1, two);
    // THEN b's position variance exceeds a's by about the held-velocity model's
    // (dropout_vel_std * 10 s)^2 per axis, and both remain SPD
    const double sd = nav::NavParams{}.dropout_vel_std_mps * 10.0;
    const double extra =
        two.b.covariance().block<2, 2>(0, 0).trace() - two.a.covariance().block<2, 2>(0, 0).trace();
    EXPECT_GT(extra, 2.0 * sd * sd * 0.9);
    EXPECT_TRUE(IsSpd(two.b.covariance()));
    EXPECT_EQ(two.b.estimate().status, nav::NavStatus::kDvlLost);
    EXPECT_EQ(two.b.counters().dvl_dropouts, 50);
}

TEST(NavCore, SimulatedGpsOutliersAreRejected) {
    // GIVEN a simulator with many GPS outliers (30..200 m)
    sim::SimParams sp;
    sp.seed = 11;
    sp.gps_outlier_prob = 0.3;
    // WHEN two legs are run
    auto tracks = sim::lawnmower_tracks(sp);
    tracks.resize(2);
    const RunResult r = run_scenario(sp, nav::NavParams{}, tracks);
    // THEN every outlier after initialisation is rejected with test ratio > 1,
    // and nearly all good fixes are accepted
    int outliers = 0, good = 0, good_acc = 0;
    bool init_seen = false;
    for (const auto &g : r.gps) {
        if (!init_seen) { // fixes up to the initialising one have no prior to gate against
            init_seen = g.r.initialised;
            continue;
        }
        if (g.outlier) {
            ++outliers;
            EXPECT_FALSE(g.r.accepted) << "outlier accepted, test ratio " << g.r.test_ratio;
            EXPECT_GT(g.r.test_ratio, 1.0);
        } else {
            ++good;
            good_acc += g.r.accepted;
        }
    }
    EXPECT_GT(outliers, 3);
    EXPECT_GE(good_acc, good - 1);
    EXPECT_EQ(r.counters.gps_rejected, outliers);
}

TEST(NavCore, ConstantCompassBiasEstimatedWithinOneDegreeAfterFixesAtBothTrackEnds) {
    // GIVEN a constant 3 deg compass bias (no slow variation), no outliers, 10 seeds
    double worst = 0.0;
    for (uint64_t seed = 20; seed < 30; ++seed) {
        sim::SimParams sp;
        sp.seed = seed;
        sp.compass_bias_rad = deg2rad(3.0);
        sp.compass_bias_var_std_rad = 0.0;
        sp.gps_outlier_prob = 0.0;
        // WHEN one 200 m track is run: the fixes before the dive and at the end of the track
        const RunResult r = run_scenario(sp, nav::NavParams{}, one_track());
        // THEN after the first end-of-track fix... and after all of them, the bias
        // estimate is within 1 deg of 3 deg
        const double est = total_heading_error(r.final_state, deg2rad(3.0));
        worst = std::max(worst, std::fabs(rad2deg(est) - 3.0));
        EXPECT_NEAR(rad2deg(est), 3.0, 1.0) << "seed " << seed;
    }
    std::printf(
        "bias error after the fixes at both ends of a 200 m track: worst of 10 seeds %.3f deg\n",
        worst);
}

TEST(NavCore, CompassBiasAfterExactlyTwoSingleFixes) {
    // GIVEN a constant 3 deg bias, and only ONE 2 m fix per surfacing reaches the filter
    double sum2 = 0.0;
    const int n = 20;
    for (int k = 0; k < n; ++k) {
        sim::SimParams sp;
        sp.seed = 40 + static_cast<uint64_t>(k);
        sp.compass_bias_rad = deg2rad(3.0);
        sp.compass_bias_var_std_rad = 0.0;
        sp.gps_outlier_prob = 0.0;
        RunHooks hooks;
        int fed_surfacing = -1;
        hooks.gps_filter = [&](const GpsSample &, bool, int surfacing) {
            if (surfacing == fed_surfacing)
                return false;
            fed_surfacing = surfacing;
            return true;
        };
        // WHEN one track is run with those two fixes (a single fix may initialise)
        nav::NavParams np;
        np.init_fixes = 1;
        const RunResult r = run_scenario(sp, np, one_track(), hooks);
        ASSERT_EQ(r.counters.gps_accepted, 2);
        const double e = total_heading_error(r.gps.back().state_after, deg2rad(3.0)) - deg2rad(3.0);
        sum2 += e * e;
    }
    // THEN the RMS bias error is near the geometric limit sqrt(2) * 2 m / 200 m = 0.8 deg,
    // i.e. "within 1 deg" holds for most but not all seeds with two single fixes
    const double rms_deg = rad2deg(std::sqrt(sum2 / n));
    std::printf("bias RMS error after exactly two single fixes (20 seeds): %.3f deg\n", rms_deg);
    EXPECT_LT(rms_deg, 1.2);
}

// Fixture: a core that has run half a track, to poke with bad input.
class NavCoreBadInput : public ::testing::Test {
  protected:
    void SetUp() override {
        sp_.seed = 13;
        sp_.gps_outlier_prob = 0.0;
        sp_.dvl_dropout_rate_per_s = 0.0;
        core_ = std::make_unique<nav::NavCore>(nav::NavParams{}, sp_.origin);
        sim_ = std::make_unique<sim::Sim>(sp_);
        sink_.core = core_.get();
        sim_->command_track(one_track()[0]);
        sim_->step_to(sp_.start_utime + 80 * 1000000LL, sink_); // dived, mid-track
        ASSERT_TRUE(core_->initialised());
    }
    struct Feed : sim::SimSink {
        nav::NavCore *core = nullptr;
        void on_heading(const HeadingSample &h) override { core->add_heading(h); }
        void on_dvl(const DvlSample &d) override { core->add_dvl(d, nullptr); }
        void on_vehicle(const VehicleSample &v) override { core->add_vehicle(v); }
        void on_gps(const GpsSample &g, bool) override { core->add_gps(g, nullptr); }
    };
    void expect_unchanged(const nav::StateVec &x, const nav::StateMat &P, int64_t t) {
        EXPECT_EQ(core_->state(), x);
        EXPECT_EQ(core_->covariance(), P);
        EXPECT_EQ(core_->utime(), t);
    }
    sim::SimParams sp_;
    std::unique_ptr<nav::NavCore> core_;
    std::unique_ptr<sim::Sim> sim_;
    Feed sink_;
};

TEST_F(NavCoreBadInput, NaNInputsRejectedAndEstimateContinues) {
    // GIVEN a running filter
    const nav::StateVec x = core_->state();
    const nav::StateMat P = core_->covariance();
    const int64_t t = core_->utime();
    const nav::NavCounters c0 = core_->counters();
    // WHEN NaN DVL, heading and GPS arrive
    DvlSample d;
    d.utime = t + 100000;
    d.valid = true;
    d.forward_mps = kNaN;
    EXPECT_STREQ(core_->add_dvl(d, nullptr).reason, nav::reject_str(nav::Reject::kNonFinite));
    HeadingSample h;
    h.utime = t + 100000;
    h.heading_rad = kNaN;
    EXPECT_STREQ(core_->add_heading(h).reason, nav::reject_str(nav::Reject::kNonFinite));
    GpsSample g;
    g.utime = t + 100000;
    g.lat_deg = kNaN;
    g.lon_deg = sp_.origin.lon_deg;
    g.fix_quality = 1;
    EXPECT_STREQ(core_->add_gps(g, nullptr).reason, nav::reject_str(nav::Reject::kNonFinite));
    // THEN nothing changed and each rejection is counted
    expect_unchanged(x, P, t);
    EXPECT_EQ(core_->counters().dvl_rejected, c0.dvl_rejected + 1);
    EXPECT_EQ(core_->counters().heading_rejected, c0.heading_rejected + 1);
    EXPECT_EQ(core_->counters().gps_invalid, c0.gps_invalid + 1);
    // AND the estimate continues with the following good input
    sim_->step_to(sp_.start_utime + 100 * 1000000LL, sink_);
    EXPECT_GT(core_->utime(), t);
    const TruthSample tr = sim_->truth();
    EXPECT_LT(
        nees2(core_->state().head<2>(), core_->covariance().block<2, 2>(0, 0), tr.x_m, tr.y_m),
        12.0);
}

TEST_F(NavCoreBadInput, AbsurdVelocityAndTimeBackwardsRejected) {
    const nav::StateVec x = core_->state();
    const nav::StateMat P = core_->covariance();
    const int64_t t = core_->utime();
    // GIVEN a running filter WHEN a 50 m/s DVL ping and a ping from the past arrive
    DvlSample d;
    d.utime = t + 100000;
    d.valid = true;
    d.forward_mps = 50.0;
    d.fom_mps = 0.02;
    EXPECT_STREQ(core_->add_dvl(d, nullptr).reason, nav::reject_str(nav::Reject::kAbsurdValue));
    d.forward_mps = 1.5;
    d.utime = t - 1000000;
    EXPECT_STREQ(core_->add_dvl(d, nullptr).reason, nav::reject_str(nav::Reject::kTimeBackwards));
    HeadingSample h;
    h.utime = t - 5000000;
    h.heading_rad = 0.1;
    EXPECT_STREQ(core_->add_heading(h).reason, nav::reject_str(nav::Reject::kTimeBackwards));
    // AND a GPS message without a fix, and one while dived
    GpsSample g;
    g.utime = t + 50000;
    g.lat_deg = sp_.origin.lat_deg;
    g.lon_deg = sp_.origin.lon_deg;
    g.fix_quality = 0;
    EXPECT_STREQ(core_->add_gps(g, nullptr).reason, nav::reject_str(nav::Reject::kNoFix));
    g.fix_quality = 1;
    EXPECT_STREQ(core_->add_gps(g, nullptr).reason, nav::reject_str(nav::Reject::kWhileDived));
    // THEN the state is unchanged
    expect_unchanged(x, P, t);
}

TEST_F(NavCoreBadInput, GpsOutlierOneKilometreAwayRejected) {
    // GIVEN the vehicle at the surface at the end of its track
    sim_->step_to(sp_.start_utime + 170 * 1000000LL + 400000, sink_); // last input: DVL
    ASSERT_EQ(sim_->mode(), VehicleMode::kSurfaced);
    const nav::StateVec x = core_->state();
    const nav::StateMat P = core_->covariance();
    const int64_t rej0 = core_->counters().gps_rejected;
    // WHEN a fix 1 km east of the estimate arrives
    GpsSample g;
    g.utime = core_->utime();
    core_->frame().to_geodetic(x(nav::kX) + 1000.0, x(nav::kY), &g.lat_deg, &g.lon_deg);
    g.h_std_m = 2.0;
    g.fix_quality = 1;
    const FixResult o = add_fix(*core_, g);
    const nav::GpsResult &r = o.r;
    EXPECT_TRUE(o.input.accepted); // taken and judged: its outcome is in on_fix
    // THEN it is rejected by the gate, its test ratio reported, the state unchanged
    EXPECT_FALSE(r.accepted);
    EXPECT_EQ(r.reason, nav::Reject::kGate);
    EXPECT_EQ(r.outcome, nav::FixOutcome::kGated);
    EXPECT_GT(r.test_ratio, 100.0);
    EXPECT_NEAR(r.innov_e_m, 1000.0, 1.0);
    EXPECT_EQ(core_->state(), x);
    EXPECT_EQ(core_->covariance(), P);
    EXPECT_EQ(core_->counters().gps_rejected, rej0 + 1);
    EXPECT_FALSE(core_->counters().last_gps_accepted);
    // AND the next good fix is accepted
    sim_->step_to(sim_->utime() + 2000000, sink_);
    EXPECT_TRUE(core_->counters().last_gps_accepted);
}

TEST(NavCore, AnOutlierAmongTheFirstFixesDoesNotInitialiseTheFilter) {
    // GIVEN a vehicle at rest at the surface at (10, 20) m and a receiver whose
    // first fix, and one more among the next, are outliers 150 m east
    const GeoOrigin origin;
    nav::NavCore core(nav::NavParams{}, origin);
    const LocalFrame frame(origin);
    std::vector<double> east = {160.0, 10.0, 10.5, 160.0, 9.5, 10.2, 10.0};
    const int64_t t0 = 1700000000000000;
    HeadingSample h;
    h.utime = t0;
    h.heading_rad = 0.0;
    h.std_rad = 0.01;
    core.add_heading(h);
    int pending = 0;
    for (size_t k = 0; k < east.size() && !core.initialised(); ++k) {
        GpsSample g;
        g.utime = t0 + static_cast<int64_t>(k) * 1000000;
        frame.to_geodetic(east[k], 20.0, &g.lat_deg, &g.lon_deg);
        g.h_std_m = 2.0;
        g.fix_quality = 1;
        const nav::GpsResult r = add_fix(core, g).r;
        if (!core.initialised()) {
            // WHEN fewer than three consistent fixes have arrived THEN it waits
            EXPECT_EQ(r.reason, nav::Reject::kNotInitialised);
            EXPECT_EQ(r.outcome, nav::FixOutcome::kPending);
            ++pending;
        } else {
            // THEN it initialises on three fixes that agree, at the good position
            EXPECT_TRUE(r.initialised);
            EXPECT_EQ(k, 6u) << "initialised after fix " << k;
        }
    }
    ASSERT_TRUE(core.initialised());
    EXPECT_NEAR(core.state()(nav::kX), 10.0, 1.0);
    EXPECT_NEAR(core.state()(nav::kY), 20.0, 1.0);
    EXPECT_EQ(core.counters().gps_init_pending, pending);
    EXPECT_EQ(core.counters().gps_rejected, 0);
}

TEST(NavCore, StampsAtOrBeforeTheEpochAreRefusedBeforeAnyTimeArithmetic) {
    // GIVEN an uninitialised core holding one candidate fix at a real time
    // (the state in which a fuzzed fix stamped near INT64_MIN once overflowed
    // the pairwise agreement check)
    const GeoOrigin origin;
    nav::NavCore core(nav::NavParams{}, origin);
    const LocalFrame frame(origin);
    const int64_t t0 = 1700000002000000;
    GpsSample g;
    g.utime = t0;
    frame.to_geodetic(10.0, 20.0, &g.lat_deg, &g.lon_deg);
    g.h_std_m = 2.0;
    g.fix_quality = 1;
    ASSERT_EQ(add_fix(core, g).r.outcome, nav::FixOutcome::kPending);
    // WHEN fixes, pings and headings stamped INT64_MIN, -1, 0, 2^62 and INT64_MAX arrive
    for (const int64_t bad : {std::numeric_limits<int64_t>::min(), int64_t{-1}, int64_t{0},
                              kUtimeMax, std::numeric_limits<int64_t>::max()}) {
        g.utime = bad;
        // THEN each is refused as an absurd value and counted
        EXPECT_STREQ(core.add_gps(g, nullptr).reason, nav::reject_str(nav::Reject::kAbsurdValue))
            << bad;
        DvlSample d;
        d.utime = bad;
        d.valid = true;
        d.forward_mps = 1.5;
        d.fom_mps = 0.02;
        EXPECT_STREQ(core.add_dvl(d, nullptr).reason, nav::reject_str(nav::Reject::kAbsurdValue))
            << bad;
        HeadingSample h;
        h.utime = bad;
        EXPECT_STREQ(core.add_heading(h).reason, nav::reject_str(nav::Reject::kAbsurdValue)) << bad;
    }
    EXPECT_EQ(core.counters().gps_invalid, 5);
    EXPECT_EQ(core.counters().dvl_rejected, 5);
    EXPECT_EQ(core.counters().heading_rejected, 5);
    // AND the candidate is still pending: the next fix is the second, not the first
    EXPECT_FALSE(core.initialised());
    EXPECT_EQ(core.counters().gps_init_pending, 1);
}

TEST(NavCore, TimeDifferenceIsDefinedForAnyTwoStamps) {
    // GIVEN stamps whose integer difference fits, and two whose difference overflows int64_t
    // WHEN dt_s THEN the first is exact and the others keep sign and magnitude
    EXPECT_EQ(dt_s(1700000000000000, 1700000001500000), 1.5);
    EXPECT_EQ(dt_s(1700000001500000, 1700000000000000), -1.5);
    const int64_t lo = std::numeric_limits<int64_t>::min();
    const int64_t hi = std::numeric_limits<int64_t>::max();
    EXPECT_NEAR(dt_s(lo, hi), 18446744073709.551615, 1e-2);
    EXPECT_NEAR(dt_s(hi, lo), -18446744073709.551615, 1e-2);
    EXPECT_NEAR(dt_s(lo, 1700000002000000), 9223372036854.775808 + 1700000002.0, 1e-2);
}

TEST(NavCore, DeterministicForTheSameSeed) {
    // GIVEN the same seed twice WHEN run THEN bit-identical NAV streams
    sim::SimParams sp;
    sp.seed = 14;
    const RunResult a = run_scenario(sp, nav::NavParams{}, one_track());
    const RunResult b = run_scenario(sp, nav::NavParams{}, one_track());
    ASSERT_EQ(a.nav_out.size(), b.nav_out.size());
    for (size_t i = 0; i < a.nav_out.size(); ++i) {
        EXPECT_EQ(a.nav_out[i].utime, b.nav_out[i].utime);
        EXPECT_EQ(a.nav_out[i].x, b.nav_out[i].x);
        EXPECT_EQ(a.nav_out[i].P, b.nav_out[i].P);
    }
}

// A bottom-lock loss that begins while the vehicle waits at the surface and
// lasts into its surface transit: the held velocity is that of a stopped
// vehicle (the low-cost-auv resets of issue 13). Returns the run and the
// largest position error and NEES during the loss.
struct SurfaceLoss {
    RunResult r;
    double max_err_m = 0.0, max_nees = 0.0;
    int steps = 0;
};
SurfaceLoss surface_transit_loss(bool helm_reports_speed) {
    sim::SimParams sp;
    sp.seed = 3;
    sp.gps_outlier_prob = 0.0;
    sp.dvl_dropout_rate_per_s = 0.0;
    const int64_t from = sp.start_utime + 5 * 1000000LL, to = sp.start_utime + 60 * 1000000LL;
    RunHooks hooks;
    hooks.dvl_mutate = [=](DvlSample *d) {
        d->valid = d->valid && (d->utime < from || d->utime >= to);
    };
    hooks.gps_filter = [=](const GpsSample &g, bool, int) {
        return g.utime < from || g.utime >= to;
    };
    if (!helm_reports_speed)
        hooks.vehicle_mutate = [](VehicleSample *v) { v->speed_mps = 0.0; };
    TrackCommand t = one_track()[0];
    t.start_y_m = 150.0; // 150 m away: 100 s of surface transit at 1.5 m/s
    t.end_y_m = 350.0;
    SurfaceLoss o;
    o.r = run_scenario(sp, nav::NavParams{}, {t}, hooks);
    for (const auto &st : o.r.steps) {
        if (st.utime < from || st.utime >= to)
            continue;
        ++o.steps;
        o.max_err_m =
            std::max(o.max_err_m, std::hypot(st.x(0) - st.truth.x_m, st.x(1) - st.truth.y_m));
        o.max_nees = std::max(o.max_nees, nees2(st.x, st.P, st.truth.x_m, st.truth.y_m));
    }
    return o;
}

TEST(NavCore, ADropoutFollowsTheHelmsSpeedAndAWorldFixedCurrent) {
    // GIVEN a DVL that loses bottom lock for 55 s while the vehicle, stopped at
    // the surface, is commanded into a 1.5 m/s surface transit, and no GPS then
    // WHEN the helm reports its commanded speed on VEHICLE
    const SurfaceLoss a = surface_transit_loss(true);
    // THEN the prediction moves with the vehicle: the truth stays inside the
    // 99.9 % ellipse (2-dof NEES < 13.8) and within 15 m throughout the loss
    ASSERT_GT(a.steps, 200);
    EXPECT_LT(a.max_nees, 13.8);
    EXPECT_LT(a.max_err_m, 15.0);
    EXPECT_EQ(a.r.counters.resets, 0);
    // WHEN the helm reports no speed THEN only the held (stopped) velocity is
    // known and the same loss ends far off: what the helm's speed is for
    const SurfaceLoss b = surface_transit_loss(false);
    EXPECT_GT(b.max_err_m, 50.0);
}

TEST(NavCore, RefusesBadParametersWithConfigErrorNamingThem) {
    // GIVEN a negative gate, or an origin at latitude 95 deg
    nav::NavParams p;
    p.gps_gate_chi2 = -1.0;
    GeoOrigin o;
    o.lat_deg = 95.0;
    // WHEN a core is built THEN it throws cov::ConfigError naming the field
    EXPECT_THROW(nav::NavCore(p, GeoOrigin{}), ConfigError);
    EXPECT_THROW(nav::NavCore(nav::NavParams{}, o), ConfigError);
    try {
        nav::NavCore c(p, GeoOrigin{});
        ADD_FAILURE() << "bad gate accepted";
    } catch (const ConfigError &e) {
        EXPECT_NE(std::string(e.what()).find("gps_gate_chi2"), std::string::npos) << e.what();
    }
}

TEST(NavReport, AWindowRepublishedVoidLeavesTheNeesTotals) {
    // GIVEN two windows' NEES, the second far outside the band (a dive whose
    // closing fix was an outlier the gate let in)
    nav::NavReport rep;
    nav::WindowNees a, b;
    a.window_id = 3;
    a.mid = a.mean = 1.0;
    a.samples = 10;
    b.window_id = 4;
    b.mid = b.mean = 877.0;
    b.samples = 10;
    rep.set_window(a);
    rep.set_window(b);
    ASSERT_EQ(rep.totals().windows, 2);
    // WHEN the reset that follows re-publishes window 4 void
    rep.drop_window(4);
    // THEN the totals describe the windows the map holds: window 3 alone
    const nav::NavReportTotals t = rep.totals();
    EXPECT_EQ(t.windows, 1);
    EXPECT_EQ(t.windows_in_band, 1);
    EXPECT_DOUBLE_EQ(t.mean_window_nees, 1.0);
}

} // namespace
} // namespace cov::test

namespace cov::test {
namespace {

TEST(NavCore, AResetNeverShrinksTheScaleBeyondItsPrior) {
    // GIVEN a DVL that reports 2.5x the true velocity over one track, so that the
    // estimate travels ~2.5x farther than the vehicle and the surface fixes are
    // gated until three agree and the filter resets
    sim::SimParams sp;
    sp.seed = 21;
    sp.gps_outlier_prob = 0.0;
    RunHooks hooks;
    hooks.dvl_mutate = [](DvlSample *d) {
        d->forward_mps *= 2.5;
        d->starboard_mps *= 2.5;
    };
    nav::NavParams np;
    // WHEN it runs
    const RunResult r = run_scenario(sp, np, one_track(), hooks);
    // THEN it reset, and the scale it restarted with is within 3 prior sigmas
    // of 1 (the GPS / estimated travel ratio of ~0.4 would have collapsed it:
    // a scale near 0 freezes every later estimate), with the rest of the
    // correction left in its variance
    ASSERT_GE(r.counters.resets, 1);
    const double lim = 3.0 * np.init_scale_std;
    EXPECT_GE(r.final_state(nav::kScale), 1.0 - lim - 0.02);
    EXPECT_LE(r.final_state(nav::kScale), 1.0 + lim + 0.02);
}

} // namespace
} // namespace cov::test
