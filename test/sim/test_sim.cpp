// Simulator core: determinism, vehicle and sensor models, the paper-like drift.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "cov/common/toml_table.hpp"
#include "covsim/sim_config.hpp"
#include "covsim/sim_core.hpp"

namespace cov::test {
namespace {

struct Log : sim::SimSink {
    std::vector<HeadingSample> heading;
    std::vector<DvlSample> dvl;
    std::vector<VehicleSample> vehicle;
    std::vector<GpsSample> gps;
    std::vector<bool> outlier;
    std::vector<TruthSample> truth;
    std::vector<VehicleMode> gps_mode;
    sim::Sim *s = nullptr;
    void on_heading(const HeadingSample &h) override { heading.push_back(h); }
    void on_dvl(const DvlSample &d) override { dvl.push_back(d); }
    void on_vehicle(const VehicleSample &v) override { vehicle.push_back(v); }
    void on_gps(const GpsSample &g, bool o) override {
        gps.push_back(g);
        outlier.push_back(o);
        gps_mode.push_back(s->mode());
    }
    void on_truth(const TruthSample &t) override { truth.push_back(t); }
};

// Runs the default lawnmower's first `n` legs.
Log run(const sim::SimParams &p, size_t n) {
    sim::Sim s(p);
    Log log;
    log.s = &s;
    auto tracks = sim::lawnmower_tracks(p);
    size_t next = 0;
    while (s.utime() < p.start_utime + 3600 * 1000000LL) {
        if (s.idle()) {
            if (next == n)
                break;
            s.command_track(tracks[next++]);
        }
        s.step_to(s.utime() + 100000, log);
    }
    return log;
}

TEST(Sim, SameSeedSameOutputDifferentSeedDifferent) {
    // GIVEN the default parameters WHEN run twice with seed 1 and once with seed 2
    sim::SimParams p;
    const Log a = run(p, 1), b = run(p, 1);
    p.seed = 2;
    const Log c = run(p, 1);
    // THEN seed 1 is bit-identical and seed 2 differs
    ASSERT_EQ(a.truth.size(), b.truth.size());
    for (size_t i = 0; i < a.truth.size(); ++i) {
        ASSERT_EQ(a.truth[i].x_m, b.truth[i].x_m);
        ASSERT_EQ(a.truth[i].y_m, b.truth[i].y_m);
    }
    ASSERT_EQ(a.dvl.size(), b.dvl.size());
    for (size_t i = 0; i < a.dvl.size(); ++i)
        ASSERT_EQ(a.dvl[i].forward_mps, b.dvl[i].forward_mps);
    EXPECT_NE(a.truth.back().x_m, c.truth.back().x_m);
}

TEST(Sim, DefaultBoxScenarioDriftsMoreThanTwentyMetresPerTrack) {
    // GIVEN the paper-like default scenario (200 m legs, compass bias, currents,
    // limited command authority) over 10 seeds
    double sum = 0.0, lo = 1e9;
    for (uint64_t seed = 1; seed <= 10; ++seed) {
        sim::SimParams p;
        p.seed = seed;
        // WHEN the first two legs are run
        const Log l = run(p, 2);
        double worst = 0.0;
        for (const auto &t : l.truth)
            if (t.track_id >= 0)
                worst = std::max(worst, std::fabs(t.cross_track_m));
        sum += worst;
        lo = std::min(lo, worst);
    }
    std::printf("max |cross-track| of the true path, 10 seeds: mean %.1f m, min %.1f m\n", sum / 10,
                lo);
    // THEN the true path leaves the planned line by more than 20 m on average, as in the paper
    EXPECT_GT(sum / 10, 20.0);
    EXPECT_LT(sum / 10, 80.0);
}

TEST(Sim, TurnRateLimitedAndSurveySpeed) {
    // GIVEN the default vehicle WHEN two legs (with a 180 deg turn) are run
    sim::SimParams p;
    p.current_east_mps = p.current_north_mps = p.current_cross_track_mps = p.current_var_std_mps =
        0;
    const Log l = run(p, 2);
    // THEN the heading never changes faster than the limit, and speed is 1.5 m/s on track
    for (size_t i = 1; i < l.truth.size(); ++i) {
        const double dpsi = std::fabs(wrap_pi(l.truth[i].heading_rad - l.truth[i - 1].heading_rad));
        EXPECT_LE(dpsi, p.max_turn_rate_rad_s * 0.1 + 1e-9);
        const double sp = std::hypot(l.truth[i].vel_east_mps, l.truth[i].vel_north_mps);
        if (sp > 0.1) {
            EXPECT_NEAR(sp, 1.5, 1e-9);
        }
    }
}

TEST(Sim, GpsOnlyWhenSurfacedWithOccasionalOutliers) {
    // GIVEN outliers enabled WHEN four legs are run
    sim::SimParams p;
    p.gps_outlier_prob = 0.1;
    const Log l = run(p, 4);
    // THEN every fix was published while surfaced, and some were outliers
    ASSERT_FALSE(l.gps.empty());
    int outliers = 0;
    for (size_t i = 0; i < l.gps.size(); ++i) {
        EXPECT_EQ(l.gps_mode[i], VehicleMode::kSurfaced);
        outliers += l.outlier[i];
    }
    EXPECT_GT(outliers, 0);
    EXPECT_LT(outliers, static_cast<int>(l.gps.size()) / 4);
}

TEST(Sim, CompassBiasAndDvlScaleAsConfigured) {
    // GIVEN a 3 deg constant bias (no slow part) and a 2 % DVL scale error
    sim::SimParams p;
    p.compass_bias_var_std_rad = 0.0;
    p.dvl_scale = 1.02;
    p.dvl_dropout_rate_per_s = 0.0;
    sim::Sim s(p);
    struct Check : sim::SimSink {
        sim::Sim *s = nullptr;
        double bias_sum = 0, ratio_sum = 0;
        int nb = 0, nr = 0;
        void on_heading(const HeadingSample &h) override {
            bias_sum += wrap_pi(h.heading_rad - s->truth().heading_rad);
            ++nb;
        }
        void on_dvl(const DvlSample &d) override {
            const TruthSample t = s->truth();
            const double v = std::hypot(t.vel_east_mps, t.vel_north_mps);
            if (v > 1.0 && d.valid) {
                ratio_sum += v / std::hypot(d.forward_mps, d.starboard_mps);
                ++nr;
            }
        }
    } c;
    c.s = &s;
    TrackCommand t;
    t.track_id = 0;
    t.end_y_m = 200;
    s.command_track(t);
    // WHEN the track is run
    s.step_to(p.start_utime + 150 * 1000000LL, c);
    // THEN compass - truth averages 3 deg and true / measured speed averages 1.02
    EXPECT_NEAR(rad2deg(c.bias_sum / c.nb), 3.0, 0.05);
    EXPECT_NEAR(c.ratio_sum / c.nr, 1.02, 0.002);
}

TEST(Sim, DvlDropoutsAtTheConfiguredRate) {
    // GIVEN a dropout onset rate of 0.02/s, mean 5 s WHEN 4 legs are run
    sim::SimParams p;
    p.dvl_dropout_rate_per_s = 0.02;
    p.dvl_dropout_mean_s = 5.0;
    const Log l = run(p, 4);
    int invalid = 0;
    for (const auto &d : l.dvl)
        invalid += !d.valid;
    // THEN roughly rate*mean = 10 % of pings are invalid
    const double frac = static_cast<double>(invalid) / static_cast<double>(l.dvl.size());
    EXPECT_GT(frac, 0.03);
    EXPECT_LT(frac, 0.25);
}

TEST(Sim, FollowsTrackCommandsAndRefusesBadOnes) {
    // GIVEN a simulator WHEN a NaN track and a zero-length track are commanded
    sim::SimParams p;
    sim::Sim s(p);
    TrackCommand bad;
    bad.track_id = 3;
    bad.end_x_m = NAN;
    const Input nan_track = s.command_track(bad);
    bad.end_x_m = 0.0;
    const Input short_track = s.command_track(bad);
    // THEN both are refused, each with the check it failed, and counted
    EXPECT_FALSE(nan_track.accepted);
    EXPECT_STREQ(nan_track.reason, "non-finite track");
    EXPECT_FALSE(short_track.accepted);
    EXPECT_STREQ(short_track.reason, "track length outside [1 m, 100 km]");
    EXPECT_EQ(s.counters().tracks_rejected, 2);
    // AND a good track 40 m east of the start
    TrackCommand t;
    t.track_id = 5;
    t.start_x_m = 40;
    t.end_x_m = 40;
    t.end_y_m = 150;
    EXPECT_TRUE(s.command_track(t));
    Log l;
    l.s = &s;
    while (!(s.idle() && s.counters().tracks_completed == 1) &&
           s.utime() < p.start_utime + 600 * 1000000LL)
        s.step_to(s.utime() + 100000, l);
    // THEN the vehicle transits, dives, runs it, and surfaces near its end
    EXPECT_EQ(s.counters().tracks_completed, 1);
    bool started = false, finished = false;
    for (const auto &v : l.vehicle) {
        started |= v.event == VehicleEvent::kTrackStarted && v.track_id == 5;
        finished |= v.event == VehicleEvent::kTrackFinished && v.track_id == 5;
    }
    EXPECT_TRUE(started);
    EXPECT_TRUE(finished);
    EXPECT_LT(std::hypot(s.truth().x_m - 40, s.truth().y_m - 150), 40.0);
}

TEST(SimConfig, DefaultFileLoadsAndBadKeysAreRefusedByName) {
    // GIVEN the shipped config WHEN loaded THEN it matches the compiled defaults
    const sim::SimParams p = sim::load_sim_config(parse_toml_file(COV_TEST_CONFIG));
    EXPECT_DOUBLE_EQ(p.speed_mps, 1.5);
    EXPECT_NEAR(p.compass_bias_rad, sim::SimParams{}.compass_bias_rad, 1e-15);
    EXPECT_DOUBLE_EQ(p.box_height_m, 200.0);
    // AND unknown keys / out-of-range values are refused naming the key
    try {
        sim::load_sim_config(parse_toml_string("[sim]\nspeed = 1.5\n"));
        ADD_FAILURE() << "unknown key accepted";
    } catch (const ConfigError &e) {
        EXPECT_NE(std::string(e.what()).find("[sim] speed"), std::string::npos) << e.what();
    }
    try {
        sim::load_sim_config(parse_toml_string("[sim]\nspeed_mps = 50\n"));
        ADD_FAILURE() << "out-of-range accepted";
    } catch (const ConfigError &e) {
        EXPECT_NE(std::string(e.what()).find("speed_mps"), std::string::npos) << e.what();
    }
    EXPECT_THROW(sim::load_sim_config(parse_toml_string("[sim]\ndvl_rate_hz = 3\n")), ConfigError);
    EXPECT_THROW(sim::load_sim_config(parse_toml_string("[sim]\nseed = \"x\"\n")), ConfigError);
}

// FNV-1a over the bit patterns of every sample the default profile emits, in
// emission order: any change of a value, a count or the order changes it.
struct Fingerprint : sim::SimSink {
    uint64_t h = 0xcbf29ce484222325ULL;
    int64_t n = 0;
    void mix(uint64_t v) {
        for (int i = 0; i < 8; ++i) {
            h ^= (v >> (8 * i)) & 0xFF;
            h *= 0x100000001b3ULL;
        }
    }
    void mixd(double d) {
        uint64_t v = 0;
        std::memcpy(&v, &d, sizeof v);
        mix(v);
    }
    void on_heading(const HeadingSample &s) override {
        mix(1);
        mix(static_cast<uint64_t>(s.utime));
        mixd(s.heading_rad);
        mixd(s.std_rad);
        ++n;
    }
    void on_dvl(const DvlSample &s) override {
        mix(2);
        mix(static_cast<uint64_t>(s.utime));
        mixd(s.forward_mps);
        mixd(s.starboard_mps);
        mixd(s.down_mps);
        mix(s.valid);
        mixd(s.fom_mps);
        mixd(s.altitude_m);
        ++n;
    }
    void on_vehicle(const VehicleSample &s) override {
        mix(3);
        mix(static_cast<uint64_t>(s.utime));
        mix(static_cast<uint64_t>(s.event));
        mix(static_cast<uint64_t>(s.mode));
        mix(static_cast<uint64_t>(s.track_id));
        mixd(s.depth_m);
        mixd(s.speed_mps);
        ++n;
    }
    void on_gps(const GpsSample &s, bool outlier) override {
        mix(4);
        mix(static_cast<uint64_t>(s.utime));
        mixd(s.lat_deg);
        mixd(s.lon_deg);
        mixd(s.alt_m);
        mixd(s.h_std_m);
        mix(static_cast<uint64_t>(s.fix_quality));
        mix(static_cast<uint64_t>(s.num_sats));
        mix(outlier);
        ++n;
    }
    void on_truth(const TruthSample &s) override {
        mix(5);
        mix(static_cast<uint64_t>(s.utime));
        for (double d :
             {s.x_m, s.y_m, s.heading_rad, s.vel_east_mps, s.vel_north_mps, s.current_east_mps,
              s.current_north_mps, s.compass_bias_rad, s.dvl_scale, s.cross_track_m})
            mixd(d);
        mix(static_cast<uint64_t>(s.track_id));
        ++n;
    }
};

// The default profile's first three lawnmower legs of `seed`, fingerprinted.
Fingerprint default_fingerprint(uint64_t seed) {
    sim::SimParams p;
    p.seed = seed;
    sim::Sim s(p);
    Fingerprint f;
    auto tracks = sim::lawnmower_tracks(p);
    size_t next = 0;
    while (s.utime() < p.start_utime + 3600 * 1000000LL) {
        if (s.idle()) {
            if (next == 3)
                break;
            s.command_track(tracks[next++]);
        }
        s.step_to(s.utime() + 100000, f);
    }
    return f;
}

TEST(SimProfiles, DefaultProfileFingerprintUnchanged) {
    // GIVEN the default profile (the paper-like scenario the goldens and mission
    // results rest on), fingerprinted before the realistic profiles were added
    struct Expect {
        uint64_t seed;
        int64_t n;
        uint64_t h;
    };
    for (const Expect &e :
         {Expect{1, 13069, 0x8e57493fe736da52ULL}, Expect{7, 14696, 0x512c6928f1e11632ULL}}) {
        // WHEN its first three lawnmower legs are run
        const Fingerprint f = default_fingerprint(e.seed);
        // THEN every heading, DVL, vehicle, GPS and truth sample is bit-identical
        EXPECT_EQ(f.n, e.n) << "seed " << e.seed;
        EXPECT_EQ(f.h, e.h) << "seed " << e.seed << ": fingerprint 0x" << std::hex << f.h;
    }
}

} // namespace
} // namespace cov::test
