// sim_recorder.hpp - the simulator tests' recorder: every sample with the
// simulator's state at its emission, and a helm that flies tracks in turn.
#ifndef COV_TEST_SIM_RECORDER_HPP
#define COV_TEST_SIM_RECORDER_HPP

#include <gtest/gtest.h>

#include <vector>

#include "covsim/sim_core.hpp"
#include "covsim/sim_profiles.hpp"

namespace cov::test {

inline sim::SimParams profile(const char *name, uint64_t seed) {
    sim::SimParams p;
    EXPECT_TRUE(sim::profile_params(name, &p)) << name;
    p.seed = seed;
    return p;
}

/** Every sample with the simulator's state at its emission. */
struct Rec : sim::SimSink {
    struct Heading {
        HeadingSample h;
        TruthSample t;
    };
    struct Dvl {
        DvlSample d;
        TruthSample t;
        VehicleMode mode;
        bool surface_lock;
    };
    struct Gps {
        GpsSample g;
        bool outlier;
        double depth_m;
        int64_t true_utime;
    };
    const sim::Sim *s = nullptr;
    std::vector<Heading> heading;
    std::vector<Dvl> dvl;
    std::vector<Gps> gps;
    std::vector<VehicleSample> vehicle;
    std::vector<DepthSample> depth;
    std::vector<double> true_depth;
    std::vector<TruthSample> truth;
    std::vector<int64_t> heading_true_us, dvl_true_us;
    void on_heading(const HeadingSample &h) override {
        heading.push_back({h, s->truth()});
        heading_true_us.push_back(s->utime());
    }
    void on_dvl(const DvlSample &d) override {
        dvl.push_back({d, s->truth(), s->mode(), s->dvl_surface_lock()});
        dvl_true_us.push_back(s->utime());
    }
    void on_gps(const GpsSample &g, bool o) override {
        gps.push_back({g, o, s->depth_m(), s->utime()});
    }
    void on_vehicle(const VehicleSample &v) override { vehicle.push_back(v); }
    void on_depth(const DepthSample &d) override {
        depth.push_back(d);
        true_depth.push_back(s->depth_m());
    }
    void on_truth(const TruthSample &t) override { truth.push_back(t); }
};

/** Fly `tracks` one after the other (each taken once the vehicle is idle). */
inline void fly(sim::Sim *s, const std::vector<TrackCommand> &tracks, Rec *rec,
                double max_s = 6 * 3600.0) {
    rec->s = s;
    size_t next = 0;
    const int64_t end = s->utime() + static_cast<int64_t>(max_s * kUsPerS);
    while (s->utime() < end) {
        if (s->idle()) {
            if (next == tracks.size())
                return;
            s->command_track(tracks[next++]);
        }
        s->step_to(s->utime() + 100000, *rec);
    }
}

inline TrackCommand track(int64_t id, double x0, double y0, double x1, double y1) {
    TrackCommand t;
    t.track_id = id;
    t.start_x_m = x0;
    t.start_y_m = y0;
    t.end_x_m = x1;
    t.end_y_m = y1;
    return t;
}

/** Short tracks back and forth on one line: many dives and surfacings. */
inline std::vector<TrackCommand> shuttle(int n, double len_m) {
    std::vector<TrackCommand> out;
    for (int i = 0; i < n; ++i)
        out.push_back(i % 2 == 0 ? track(i, 0, 0, 0, len_m) : track(i, 0, len_m, 0, 0));
    return out;
}

} // namespace cov::test

#endif // COV_TEST_SIM_RECORDER_HPP
