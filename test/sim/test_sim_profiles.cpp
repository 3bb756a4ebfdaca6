// Realistic sensor-error profiles (sim_profiles.hpp): each model's statistics
// are what the profile says, drawn per seed, per surfacing or per message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cov/common/toml_table.hpp"
#include "covsim/sim_config.hpp"
#include "covsim/sim_core.hpp"
#include "covsim/sim_profiles.hpp"
#include "sim_recorder.hpp"

namespace cov::test {
namespace {

TEST(SimProfiles, LowCostPerSeedDrawsWithinTheirRanges) {
    // GIVEN the low-cost-auv profile WHEN 300 seeds draw their errors
    double b0_lo = 1e9, b0_hi = 0, dev_hi = 0, sc_lo = 1e9, sc_hi = 0, mis_hi = 0;
    int b0_neg = 0, sc_neg = 0, mis_neg = 0;
    for (uint64_t seed = 1; seed <= 300; ++seed) {
        const sim::Sim s(profile("low-cost-auv", seed));
        const sim::SimTrueErrors &e = s.true_errors();
        const double b0 = std::fabs(rad2deg(e.compass_b0_rad));
        const double dev = rad2deg(std::hypot(e.compass_b1_rad, e.compass_b2_rad));
        const double sc = std::fabs(e.dvl_scale - 1.0);
        const double mis = std::fabs(rad2deg(e.dvl_misalign_rad));
        // THEN each is within the profile's range ...
        ASSERT_GE(b0, 2.0 - 1e-9);
        ASSERT_LE(b0, 8.0 + 1e-9);
        ASSERT_LE(dev, 5.0 + 1e-9);
        ASSERT_GE(sc, 0.03 - 1e-12);
        ASSERT_LE(sc, 0.08 + 1e-12);
        ASSERT_LE(mis, 3.0 + 1e-9);
        b0_lo = std::min(b0_lo, b0), b0_hi = std::max(b0_hi, b0), dev_hi = std::max(dev_hi, dev);
        sc_lo = std::min(sc_lo, sc), sc_hi = std::max(sc_hi, sc), mis_hi = std::max(mis_hi, mis);
        b0_neg += e.compass_b0_rad < 0, sc_neg += e.dvl_scale < 1.0,
            mis_neg += e.dvl_misalign_rad < 0;
    }
    // ... and the draws fill it, with both signs (300 uniform draws)
    EXPECT_LT(b0_lo, 2.5);
    EXPECT_GT(b0_hi, 7.5);
    EXPECT_GT(dev_hi, 4.5);
    EXPECT_LT(sc_lo, 0.035);
    EXPECT_GT(sc_hi, 0.075);
    EXPECT_GT(mis_hi, 2.7);
    for (int neg : {b0_neg, sc_neg, mis_neg}) {
        EXPECT_GT(neg, 100);
        EXPECT_LT(neg, 200);
    }
}

/** Least-squares fit of err = b0 + b1 cos psi + b2 sin psi (3x3 normal equations). */
void fit_deviation(const std::vector<Rec::Heading> &hs, double b[3], double *rms) {
    double a[3][4] = {};
    for (const auto &h : hs) {
        const double x[3] = {1.0, std::cos(h.t.heading_rad), std::sin(h.t.heading_rad)};
        const double y = wrap_pi(h.h.heading_rad - h.t.heading_rad);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j)
                a[i][j] += x[i] * x[j];
            a[i][3] += x[i] * y;
        }
    }
    for (int c = 0; c < 3; ++c) // Gauss-Jordan; the matrix is SPD (headings all round)
        for (int r = 0; r < 3; ++r) {
            if (r == c)
                continue;
            const double f = a[r][c] / a[c][c];
            for (int k = 0; k < 4; ++k)
                a[r][k] -= f * a[c][k];
        }
    for (int i = 0; i < 3; ++i)
        b[i] = a[i][3] / a[i][i];
    double ss = 0.0;
    for (const auto &h : hs) {
        const double r =
            wrap_pi(h.h.heading_rad - h.t.heading_rad) -
            (b[0] + b[1] * std::cos(h.t.heading_rad) + b[2] * std::sin(h.t.heading_rad));
        ss += r * r;
    }
    *rms = std::sqrt(ss / static_cast<double>(hs.size()));
}

TEST(SimProfiles, LowCostCompassDeviationHasTheHardIronForm) {
    for (uint64_t seed : {3, 11, 29}) {
        // GIVEN a low-cost-auv seed without the slow bias part
        sim::SimParams p = profile("low-cost-auv", seed);
        p.compass_bias_var_std_rad = 0.0;
        sim::Sim s(p);
        // WHEN it runs tracks out from the start in 8 directions (and back on the surface)
        std::vector<TrackCommand> star;
        for (int k = 0; k < 8; ++k) {
            const double a = k * kPi / 4;
            star.push_back(track(k, 0, 0, 60 * std::sin(a), 60 * std::cos(a)));
        }
        Rec rec;
        fly(&s, star, &rec);
        ASSERT_EQ(s.counters().tracks_completed, 8);
        // THEN measured - true heading fits b0 + b1 cos psi + b2 sin psi with the
        // drawn coefficients, leaving only the compass' white noise
        double b[3], rms = 0;
        fit_deviation(rec.heading, b, &rms);
        const sim::SimTrueErrors &e = s.true_errors();
        EXPECT_NEAR(rad2deg(b[0]), rad2deg(e.compass_b0_rad), 0.05) << "seed " << seed;
        EXPECT_NEAR(rad2deg(b[1]), rad2deg(e.compass_b1_rad), 0.05) << "seed " << seed;
        EXPECT_NEAR(rad2deg(b[2]), rad2deg(e.compass_b2_rad), 0.05) << "seed " << seed;
        EXPECT_NEAR(rad2deg(rms), rad2deg(p.compass_noise_std_rad), 0.05) << "seed " << seed;
        // AND TRUTH's compass_bias_rad is that total error at the heading of the moment
        double worst = 0.0;
        for (const auto &h : rec.heading)
            worst = std::max(worst, std::fabs(wrap_pi(h.h.heading_rad - h.t.heading_rad) -
                                              h.t.compass_bias_rad));
        EXPECT_LT(rad2deg(worst), 5.0 * rad2deg(p.compass_noise_std_rad));
    }
}

TEST(SimProfiles, LowCostDvlScaleAndMisalignmentAsDrawn) {
    for (uint64_t seed : {2, 5}) {
        // GIVEN a low-cost-auv seed WHEN a 400 m track is run
        sim::SimParams p = profile("low-cost-auv", seed);
        sim::Sim s(p);
        Rec rec;
        fly(&s, {track(0, 0, 0, 0, 400)}, &rec);
        // THEN measured / true speed is 1 / dvl_scale and the measured direction
        // in the body frame is turned by -misalignment (the DVL's frame is yawed)
        double ratio = 0, turn = 0;
        int n = 0;
        for (const auto &d : rec.dvl) {
            if (!d.d.valid || d.mode != VehicleMode::kOnTrack)
                continue;
            const double psi = d.t.heading_rad, ve = d.t.vel_east_mps, vn = d.t.vel_north_mps;
            const double fwd = ve * std::sin(psi) + vn * std::cos(psi);
            const double stb = ve * std::cos(psi) - vn * std::sin(psi);
            ratio += std::hypot(fwd, stb) / std::hypot(d.d.forward_mps, d.d.starboard_mps);
            turn += wrap_pi(std::atan2(stb, fwd) - std::atan2(d.d.starboard_mps, d.d.forward_mps));
            ++n;
        }
        ASSERT_GT(n, 500);
        const sim::SimTrueErrors &e = s.true_errors();
        EXPECT_NEAR(ratio / n, e.dvl_scale, 0.002) << "seed " << seed;
        EXPECT_NEAR(rad2deg(turn / n), rad2deg(e.dvl_misalign_rad), 0.1) << "seed " << seed;
        EXPECT_GT(std::fabs(e.dvl_scale - 1.0), 0.03 - 1e-12);
    }
}

/** Durations of the runs of invalid pings, from the first invalid ping to the next valid one, s. */
std::vector<double> invalid_runs_s(const std::vector<Rec::Dvl> &dvl) {
    std::vector<double> out;
    int64_t start = -1;
    for (const auto &d : dvl) {
        if (!d.d.valid && start < 0)
            start = d.d.utime;
        if (d.d.valid && start >= 0) {
            out.push_back(dt_s(start, d.d.utime));
            start = -1;
        }
    }
    return out;
}

TEST(SimProfiles, LowCostBottomLockLossesLastTenToSixtySeconds) {
    // GIVEN the low-cost-auv profile with only its long bottom-lock losses
    // (the short dropouts off) over 4 seeds
    std::vector<double> runs;
    double locked_s = 0;
    for (uint64_t seed = 1; seed <= 4; ++seed) {
        sim::SimParams p = profile("low-cost-auv", seed);
        p.dvl_dropout_rate_per_s = 0.0;
        sim::Sim s(p);
        Rec rec;
        // WHEN a 3 km track is run (about 2000 s)
        fly(&s, {track(0, 0, 0, 0, 3000)}, &rec);
        const std::vector<double> r = invalid_runs_s(rec.dvl);
        runs.insert(runs.end(), r.begin(), r.end());
        locked_s += dt_s(rec.dvl.front().d.utime, rec.dvl.back().d.utime);
    }
    // THEN every loss lasts 10-60 s (to the next ping, 0.2 s) ...
    for (double d : runs) {
        EXPECT_GE(d, 10.0 - 1e-6);
        EXPECT_LE(d, 60.0 + 0.2 + 1e-6);
    }
    // ... and they come at about 1 per 300 s (Poisson: 27 expected over ~8000 s)
    const double expected = locked_s / 300.0;
    std::printf("%zu bottom-lock losses in %.0f s (expected about %.0f)\n", runs.size(), locked_s,
                expected);
    EXPECT_GT(static_cast<double>(runs.size()), 0.5 * expected);
    EXPECT_LT(static_cast<double>(runs.size()), 1.5 * expected);
}

TEST(SimProfiles, GliderDvlPeriodTwoToFiveSecondsPerSeed) {
    // GIVEN the glider profile WHEN 100 seeds draw their DVL period
    double lo = 1e9, hi = 0;
    for (uint64_t seed = 1; seed <= 100; ++seed) {
        const sim::Sim s(profile("glider", seed));
        const double period_s = static_cast<double>(s.true_errors().dvl_period_us) / kUsPerS;
        // THEN it is 2-5 s (0.2-0.5 Hz), and the draws fill that range
        ASSERT_GE(period_s, 2.0);
        ASSERT_LE(period_s, 5.0);
        lo = std::min(lo, period_s), hi = std::max(hi, period_s);
    }
    EXPECT_LT(lo, 2.2);
    EXPECT_GT(hi, 4.8);
    // AND a run pings at that period, give or take the stamps' jitter
    sim::Sim s(profile("glider", 4));
    Rec rec;
    fly(&s, {track(0, 0, 0, 0, 100)}, &rec);
    const double period_s = static_cast<double>(s.true_errors().dvl_period_us) / kUsPerS;
    ASSERT_GT(rec.dvl.size(), 50u);
    for (size_t i = 1; i < rec.dvl.size(); ++i)
        EXPECT_NEAR(dt_s(rec.dvl[i - 1].d.utime, rec.dvl[i].d.utime), period_s, 0.010 + 1e-6);
}

TEST(SimProfiles, GliderSurfaceIntervalsTwoToTwentyMinutesDriftingWithTheCurrent) {
    // GIVEN the glider profile WHEN 3 seeds fly 12 short tracks each (36 surfacings)
    std::vector<double> intervals;
    for (uint64_t seed = 1; seed <= 3; ++seed) {
        sim::Sim s(profile("glider", seed));
        Rec rec;
        rec.s = &s;
        const std::vector<TrackCommand> tracks = shuttle(12, 20);
        size_t next = 0;
        int64_t surfaced_us = -1;
        int64_t interval_us = 0;
        while (s.utime() < s.params().start_utime + 12 * 3600 * 1000000LL) {
            if (s.idle()) {
                if (surfaced_us >= 0) // the interval ended: the next track is taken now
                    intervals.push_back(dt_s(surfaced_us, s.utime()));
                surfaced_us = -1;
                if (next == tracks.size())
                    break;
                s.command_track(tracks[next++]);
            }
            const size_t n_vehicle = rec.vehicle.size();
            const size_t n_truth = rec.truth.size();
            s.step_to(s.utime() + 20000, rec);
            for (size_t i = n_vehicle; i < rec.vehicle.size(); ++i)
                if (rec.vehicle[i].event == VehicleEvent::kSurfaced) {
                    surfaced_us = rec.vehicle[i].utime;
                    interval_us = s.surface_interval_us();
                }
            // THEN while it waits at the surface it drifts with the current, unpropelled
            if (surfaced_us >= 0)
                for (size_t i = n_truth; i < rec.truth.size(); ++i) {
                    EXPECT_NEAR(rec.truth[i].vel_east_mps, rec.truth[i].current_east_mps, 1e-12);
                    EXPECT_NEAR(rec.truth[i].vel_north_mps, rec.truth[i].current_north_mps, 1e-12);
                }
            (void)interval_us;
        }
        ASSERT_EQ(s.counters().tracks_completed, 12) << "seed " << seed;
    }
    // AND each interval is 2-20 min (to the 20 ms step), filling the range
    ASSERT_EQ(intervals.size(), 36u); // 12 surfacings per seed
    double lo = 1e9, hi = 0;
    for (double d : intervals) {
        EXPECT_GE(d, 120.0 - 1e-6);
        EXPECT_LE(d, 1200.0 + 0.02 + 1e-6);
        lo = std::min(lo, d), hi = std::max(hi, d);
    }
    EXPECT_LT(lo, 300.0);
    EXPECT_GT(hi, 1000.0);
}

TEST(SimProfiles, GliderDvlAtTheSurfaceLocksOnWrongVelocitiesOrNotAtAll) {
    // GIVEN the glider profile WHEN 4 seeds fly 10 short tracks each
    int wrong_lock = 0, no_lock = 0;
    for (uint64_t seed = 1; seed <= 4; ++seed) {
        sim::SimParams p = profile("glider", seed);
        sim::Sim s(p);
        Rec rec;
        fly(&s, shuttle(10, 20), &rec);
        // THEN in each surface drift (vehicle stopped) the DVL either reports no
        // lock at all, or a lock whose mean velocity is 30-70 deg off the true drift
        double se = 0, sn = 0, te = 0, tn = 0;
        int valid = 0, invalid = 0;
        bool lock = false;
        auto close_drift = [&]() {
            if (valid + invalid < 20)
                return;
            if (!lock) {
                EXPECT_EQ(valid, 0) << "seed " << seed << ": a lock in a no-lock drift";
                ++no_lock;
                return;
            }
            // (invalid pings here are the profile's short dropouts)
            ASSERT_GT(valid, 10);
            const double off = std::fabs(rad2deg(wrap_pi(std::atan2(se, sn) - std::atan2(te, tn))));
            EXPECT_GE(off, 30.0 - 3.0 - 3.0) << "seed " << seed; // - misalignment - noise
            EXPECT_LE(off, 70.0 + 3.0 + 3.0) << "seed " << seed;
            ++wrong_lock;
        };
        bool in_drift = false;
        for (const auto &d : rec.dvl) {
            const bool drifting = d.mode == VehicleMode::kSurfaced &&
                                  std::hypot(d.t.vel_east_mps - d.t.current_east_mps,
                                             d.t.vel_north_mps - d.t.current_north_mps) < 1e-9;
            if (!drifting) {
                if (in_drift)
                    close_drift();
                in_drift = false;
                continue;
            }
            if (!in_drift)
                se = sn = te = tn = 0, valid = invalid = 0, lock = d.surface_lock;
            in_drift = true;
            if (!d.d.valid) {
                ++invalid;
                continue;
            }
            ++valid;
            const double psi = d.t.heading_rad; // measured velocity, true heading: earth frame
            se += d.d.forward_mps * std::sin(psi) + d.d.starboard_mps * std::cos(psi);
            sn += d.d.forward_mps * std::cos(psi) - d.d.starboard_mps * std::sin(psi);
            te += d.t.vel_east_mps;
            tn += d.t.vel_north_mps;
        }
        if (in_drift)
            close_drift();
    }
    std::printf("surface drifts: %d with a wrong lock, %d without lock\n", wrong_lock, no_lock);
    // AND both happen (probability 0.5 each per surfacing)
    EXPECT_GT(wrong_lock, 5);
    EXPECT_GT(no_lock, 5);
}

TEST(SimProfiles, GliderGpsFixesGoOnInTheFirstMetresOfADive) {
    // GIVEN the glider profile without GPS outliers WHEN 3 seeds fly 6 tracks
    int submerged = 0, deeper_than_1m = 0;
    for (uint64_t seed = 1; seed <= 3; ++seed) {
        sim::SimParams p = profile("glider", seed);
        p.gps_outlier_prob = 0.0;
        sim::Sim s(p);
        Rec rec;
        fly(&s, shuttle(6, 60), &rec);
        // THEN fixes arrive while the vehicle is below the surface, down to at
        // most 6.6 m, all flagged as not of the vehicle, all near the dive point
        double lat0 = 0, lon0 = 0;
        for (const auto &g : rec.gps) {
            if (g.depth_m <= 0.0) {
                lat0 = g.g.lat_deg, lon0 = g.g.lon_deg; // the last surface fix
                continue;
            }
            ++submerged;
            deeper_than_1m += g.depth_m > 1.0;
            EXPECT_LE(g.depth_m, 6.6);
            EXPECT_TRUE(g.outlier);
            double x0, y0, x1, y1;
            s.frame().to_local(lat0, lon0, &x0, &y0);
            s.frame().to_local(g.g.lat_deg, g.g.lon_deg, &x1, &y1);
            EXPECT_LT(std::hypot(x1 - x0, y1 - y0),
                      6 * p.gps_noise_std_m + 1.0); // 2 noises + 0.3 m/s
        }
        // AND only on the way down: at 0.2 m/s, 6.6 m is reached within 34 fixes
        int in_dive = 0;
        size_t gi = 0;
        for (const auto &v : rec.vehicle) {
            for (; gi < rec.gps.size() && rec.gps[gi].true_utime <= v.utime; ++gi)
                in_dive += rec.gps[gi].depth_m > 0.0;
            if (v.event == VehicleEvent::kSurfaced) {
                EXPECT_LE(in_dive, 34) << "seed " << seed;
                in_dive = 0;
            }
        }
        EXPECT_EQ(
            s.counters().gps_submerged,
            static_cast<int64_t>(std::count_if(rec.gps.begin(), rec.gps.end(),
                                               [](const Rec::Gps &g) { return g.depth_m > 0; })));
    }
    std::printf("%d fixes below the surface, %d deeper than 1 m\n", submerged, deeper_than_1m);
    EXPECT_GT(submerged, 30);
    EXPECT_GT(deeper_than_1m, 15);
}

TEST(SimProfiles, GliderSensorClocksConstantOffsetsAndBoundedJitter) {
    // GIVEN the glider profile WHEN 2 seeds fly a track
    for (uint64_t seed : {1, 2}) {
        sim::Sim s(profile("glider", seed));
        Rec rec;
        fly(&s, {track(0, 0, 0, 0, 60)}, &rec);
        const sim::SimTrueErrors &e = s.true_errors();
        // THEN each sensor's stamp - true time is its constant offset (|.| <= 0.5 s)
        // plus a jitter within +-5 ms that does vary
        auto check = [&](const char *name, int64_t offset_us, const std::vector<int64_t> &stamp,
                         const std::vector<int64_t> &truth) {
            ASSERT_EQ(stamp.size(), truth.size());
            ASSERT_GT(stamp.size(), 10u);
            EXPECT_LE(std::llabs(offset_us), 500000) << name;
            int64_t jmax = 0;
            for (size_t i = 0; i < stamp.size(); ++i) {
                const int64_t j = stamp[i] - truth[i] - offset_us;
                EXPECT_LE(std::llabs(j), 5000) << name << " message " << i;
                jmax = std::max<int64_t>(jmax, std::llabs(j));
            }
            EXPECT_GT(jmax, 1000) << name << ": no jitter";
        };
        std::vector<int64_t> hs, ds, gs, gt;
        for (const auto &h : rec.heading)
            hs.push_back(h.h.utime);
        for (const auto &d : rec.dvl)
            ds.push_back(d.d.utime);
        for (const auto &g : rec.gps)
            gs.push_back(g.g.utime), gt.push_back(g.true_utime);
        check("compass", e.clock_offset_us[sim::kClockCompass], hs, rec.heading_true_us);
        check("dvl", e.clock_offset_us[sim::kClockDvl], ds, rec.dvl_true_us);
        check("gps", e.clock_offset_us[sim::kClockGps], gs, gt);
        // AND the three offsets differ from each other
        EXPECT_NE(e.clock_offset_us[0], e.clock_offset_us[1]);
        EXPECT_NE(e.clock_offset_us[1], e.clock_offset_us[2]);
    }
}

TEST(SimProfiles, DepthAtOneHertzWithDescentAndAscent) {
    // GIVEN the low-cost-auv profile (0.5 m/s descent and ascent, 5 m dive)
    sim::SimParams p = profile("low-cost-auv", 1);
    sim::Sim s(p);
    Rec rec;
    // WHEN a 200 m track is run
    fly(&s, {track(0, 0, 0, 0, 200)}, &rec);
    ASSERT_GT(rec.depth.size(), 100u);
    // THEN DEPTH comes at 1 Hz with the sensor's noise about the true depth ...
    double ss = 0;
    for (size_t i = 0; i < rec.depth.size(); ++i) {
        if (i > 0) {
            EXPECT_EQ(rec.depth[i].utime - rec.depth[i - 1].utime, 1000000);
        }
        const double r = rec.depth[i].depth_m - rec.true_depth[i];
        EXPECT_LT(std::fabs(r), 5 * p.depth_noise_std_m);
        ss += r * r;
        EXPECT_DOUBLE_EQ(rec.depth[i].std_m, p.depth_noise_std_m);
    }
    EXPECT_NEAR(std::sqrt(ss / static_cast<double>(rec.depth.size())), p.depth_noise_std_m, 0.01);
    // ... and the true depth ramps 0 -> 5 m at 0.5 m/s after the dive and back before the end
    double max_rate = 0, max_depth = 0;
    for (size_t i = 1; i < rec.true_depth.size(); ++i) {
        max_rate = std::max(max_rate, std::fabs(rec.true_depth[i] - rec.true_depth[i - 1]));
        max_depth = std::max(max_depth, rec.true_depth[i]);
    }
    EXPECT_LE(max_rate, 0.5 + 1e-9);
    EXPECT_DOUBLE_EQ(max_depth, p.dive_depth_m);
    int64_t dived = -1;
    for (const auto &v : rec.vehicle)
        if (v.event == VehicleEvent::kDived)
            dived = v.utime;
    ASSERT_GE(dived, 0);
    for (size_t i = 0; i < rec.depth.size(); ++i) {
        const double since_s = dt_s(dived, rec.depth[i].utime);
        if (since_s > 0 && since_s < 9.5) {
            EXPECT_NEAR(rec.true_depth[i], 0.5 * since_s, 0.02);
        }
    }
    EXPECT_LT(rec.true_depth.back(), 1e-12); // surfaced at the end
}

TEST(SimProfiles, DefaultProfilePublishesDepthAtOneHertzAsVehicleSays) {
    // GIVEN the default profile WHEN one leg is run
    sim::SimParams p;
    sim::Sim s(p);
    Rec rec;
    fly(&s, {track(0, 0, 0, 0, 100)}, &rec);
    // THEN DEPTH comes at 1 Hz: 0 at the surface, dive_depth_m at once on track
    ASSERT_GT(rec.depth.size(), 60u);
    for (size_t i = 0; i < rec.depth.size(); ++i) {
        EXPECT_TRUE(rec.true_depth[i] == 0.0 || rec.true_depth[i] == p.dive_depth_m);
        EXPECT_LT(std::fabs(rec.depth[i].depth_m - rec.true_depth[i]), 5 * p.depth_noise_std_m);
    }
    for (const auto &v : rec.vehicle)
        EXPECT_EQ(v.depth_m, v.mode == VehicleMode::kOnTrack ? p.dive_depth_m : 0.0);
}

TEST(SimProfiles, ConfigProfileSetsDefaultsAndExplicitKeysOverride) {
    // GIVEN [sim] profile = "glider" with one explicit key
    const sim::SimParams g = sim::load_sim_config(
        parse_toml_string("[sim]\nprofile = \"glider\"\nsurface_time_max_s = 600\n"));
    // THEN the profile's values are the defaults and the explicit key overrides
    EXPECT_EQ(g.profile, "glider");
    EXPECT_DOUBLE_EQ(g.speed_mps, 0.3);
    EXPECT_DOUBLE_EQ(g.surface_time_s, 120.0);
    EXPECT_DOUBLE_EQ(g.surface_time_max_s, 600.0);
    EXPECT_TRUE(g.dvl_surface_faults);
    // AND the shipped config loads as the default profile; an unknown profile is
    // refused naming the key and the choices
    const sim::SimParams d = sim::load_sim_config(parse_toml_file(COV_TEST_CONFIG));
    EXPECT_EQ(d.profile, "default");
    EXPECT_EQ(d.dvl_scale_err_max, 0.0);
    try {
        sim::load_sim_config(parse_toml_string("[sim]\nprofile = \"kind\"\n"));
        ADD_FAILURE() << "unknown profile accepted";
    } catch (const ConfigError &e) {
        const std::string w = e.what();
        EXPECT_NE(w.find("[sim] profile"), std::string::npos) << w;
        EXPECT_NE(w.find("low-cost-auv"), std::string::npos) << w;
    }
    EXPECT_THROW(sim::load_sim_config(parse_toml_string(
                     "[sim]\ndvl_scale_err_min = 0.2\ndvl_scale_err_max = 0.1\n")),
                 ConfigError);
}

} // namespace
} // namespace cov::test
