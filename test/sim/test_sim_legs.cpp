// covsim follows a leg of any heading: captured from a transit and flown by
// line-of-sight guidance on the leg's own line (issue 15, item 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "covsim/sim_core.hpp"

namespace cov::test {
namespace {

constexpr double kDeg = kPi / 180.0;

// The leg under test: from (x0, y0), heading psi, length L; the vehicle starts
// 60 m behind its start and 40 m to starboard, pointing along it.
struct LegRun {
    bool finished = false;      ///< EVENT_TRACK_FINISHED of the leg
    double end_error_m = 0.0;   ///< true position at the finish - the leg's end
    double end_along_m = 0.0;   ///< the same, along the leg (+ beyond its end)
    double max_xte_m = 0.0;     ///< max |cross-track| of the true path on the leg
    double settled_xte_m = 0.0; ///< the same over the leg's second half
    double tail_xte_m = 0.0;    ///< the same over its last 10 %
    std::vector<double> xte_m;  ///< TRUTH cross_track_m on the leg, in order
};

struct LegSink : sim::SimSink {
    int64_t id = 0;
    const sim::Sim *s = nullptr;
    double x0 = 0, y0 = 0, fx = 0, fy = 0, len = 0;
    LegRun *out = nullptr;
    void on_truth(const TruthSample &t) override {
        if (t.track_id != id || s->mode() != VehicleMode::kOnTrack)
            return;
        const double along = (t.x_m - x0) * fx + (t.y_m - y0) * fy;
        const double a = std::fabs(t.cross_track_m);
        out->xte_m.push_back(t.cross_track_m);
        out->max_xte_m = std::max(out->max_xte_m, a);
        if (along > 0.5 * len)
            out->settled_xte_m = std::max(out->settled_xte_m, a);
        if (along > 0.9 * len)
            out->tail_xte_m = std::max(out->tail_xte_m, a);
    }
    void on_vehicle(const VehicleSample &v) override {
        out->finished |= v.event == VehicleEvent::kTrackFinished && v.track_id == id;
    }
};

// The approach: the vehicle starts `behind_m` behind the leg's start and
// `stbd_m` to its starboard, heading turn_deg from the leg's heading.
struct Approach {
    double behind_m = 60.0, stbd_m = 40.0, turn_deg = 0.0;
};

LegRun fly_leg(sim::SimParams p, double heading_deg, double len_m, Approach a = {}) {
    const double psi = heading_deg * kDeg;
    const double fx = std::sin(psi), fy = std::cos(psi), nx = std::cos(psi), ny = -std::sin(psi);
    const double x0 = 37.0, y0 = -12.0; // anywhere: the leg need not start at the origin
    p.start_x_m = x0 - a.behind_m * fx + a.stbd_m * nx;
    p.start_y_m = y0 - a.behind_m * fy + a.stbd_m * ny;
    p.start_heading_rad = psi + a.turn_deg * kDeg;
    sim::Sim s(p);
    TrackCommand t;
    t.track_id = 4;
    t.start_x_m = x0;
    t.start_y_m = y0;
    t.end_x_m = x0 + len_m * fx;
    t.end_y_m = y0 + len_m * fy;
    EXPECT_TRUE(s.command_track(t).accepted);
    LegRun r;
    LegSink sink;
    sink.id = t.track_id;
    sink.s = &s;
    sink.x0 = x0, sink.y0 = y0, sink.fx = fx, sink.fy = fy, sink.len = len_m;
    sink.out = &r;
    const int64_t t_end = p.start_utime + static_cast<int64_t>(4.0 * len_m / p.speed_mps * 1e6);
    while (!r.finished && s.utime() < t_end)
        s.step_to(s.utime() + 100000, sink);
    const TruthSample e = s.truth();
    r.end_error_m = std::hypot(e.x_m - t.end_x_m, e.y_m - t.end_y_m);
    r.end_along_m = (e.x_m - t.end_x_m) * fx + (e.y_m - t.end_y_m) * fy;
    return r;
}

// The simulator with every error off: still water, a perfect compass and DVL,
// exact GPS. The helm's dead reckoning is then the truth (up to its 5 Hz DVL
// integration), so what remains is the guidance itself.
sim::SimParams errors_off() {
    sim::SimParams p;
    p.current_east_mps = p.current_north_mps = p.current_cross_track_mps = 0.0;
    p.current_var_std_mps = 0.0;
    p.compass_bias_rad = p.compass_bias_var_std_rad = p.compass_noise_std_rad = 0.0;
    p.dvl_noise_std_mps = 0.0;
    p.dvl_scale = 1.0;
    p.dvl_dropout_rate_per_s = 0.0;
    p.gps_noise_std_m = 0.0;
    p.gps_outlier_prob = 0.0;
    return p;
}

// Worst cross-track excursion of a capture: the vehicle dives inside the
// capture radius of the start and may have to turn up to 180 deg at its
// minimum radius R = v / r_max (14.3 m at 1.5 m/s, 6 deg/s): 2 R + radius.
double capture_bound_m(const sim::SimParams &p) {
    return 2.0 * p.speed_mps / p.max_turn_rate_rad_s + p.capture_radius_m;
}

const double kHeadings[] = {0.0, 37.0, 90.0, 180.0};

// GIVEN the simulator with every error off WHEN 400 m legs at 0, 37, 90 and 180 deg
// are each captured from the same relative start (60 m behind, 40 m to starboard)
// THEN each is finished within 1 m of its end, never leaves the line by more than
// the capture bound, is within 0.5 m of it over its second half, and its
// cross-track profile is the same at every heading (to 1 mm): nothing assumes north.
TEST(SimLegs, ErrorsOffFollowsLegsOfAnyHeading) {
    const sim::SimParams p = errors_off();
    const LegRun ref = fly_leg(p, 0.0, 400.0);
    for (const double h : kHeadings) {
        const LegRun r = fly_leg(p, h, 400.0);
        std::printf("errors off, %5.1f deg: end %.3f m (along %+.3f), max |xte| %.2f m, "
                    "second half %.3f m\n",
                    h, r.end_error_m, r.end_along_m, r.max_xte_m, r.settled_xte_m);
        EXPECT_TRUE(r.finished) << h << " deg";
        EXPECT_LT(r.end_error_m, 1.0) << h << " deg";
        EXPECT_LT(r.max_xte_m, capture_bound_m(p)) << h << " deg";
        EXPECT_LT(r.settled_xte_m, 0.5) << h << " deg";
        ASSERT_EQ(r.xte_m.size(), ref.xte_m.size()) << h << " deg";
        double diff = 0.0;
        for (size_t i = 0; i < r.xte_m.size(); ++i)
            diff = std::max(diff, std::fabs(r.xte_m[i] - ref.xte_m[i]));
        EXPECT_LT(diff, 1e-3) << h << " deg: the profile differs from north's";
    }
}

// GIVEN every error off and a 400 m leg at 37 deg WHEN the vehicle comes to its
// start from ahead (a U-turn after the dive), from port, from starboard pointing
// away, and already on it pointing back THEN it captures the line every time:
// finished within 1 m of the end, the swing within the capture bound 2 R +
// capture radius, and within 0.5 m of the line over the last 10 %. (The command
// authority makes it slow: from 2 R = 29 m off it closes at v sin 8 deg = 0.21
// m/s to within lookahead x tan 8 deg = 8.4 m, ~145 m along, then by exp(-s / 60
// m): 0.5 m ~315 m along. docs/planning-geometry.md: approach from behind.)
TEST(SimLegs, ErrorsOffCapturesTheLegFromAnyApproach) {
    const sim::SimParams p = errors_off();
    const Approach approaches[] = {
        {-80.0, 0.0, 180.0}, {0.0, -50.0, 90.0}, {20.0, 30.0, 90.0}, {0.0, 0.0, 180.0}};
    double worst = 0.0;
    for (const Approach &a : approaches) {
        const LegRun r = fly_leg(p, 37.0, 400.0, a);
        std::printf("errors off, 37 deg, from %+.0f m behind, %+.0f m starboard, heading "
                    "%+.0f deg: end %.2f m, max |xte| %.1f m, last 10 %% %.2f m\n",
                    a.behind_m, a.stbd_m, a.turn_deg, r.end_error_m, r.max_xte_m, r.tail_xte_m);
        EXPECT_TRUE(r.finished);
        EXPECT_LT(r.end_error_m, 1.0);
        EXPECT_LT(r.max_xte_m, capture_bound_m(p));
        EXPECT_LT(r.tail_xte_m, 0.5);
        worst = std::max(worst, r.max_xte_m);
    }
    // AND the U-turn really swings wide (the bound is not vacuous)
    EXPECT_GT(worst, p.speed_mps / p.max_turn_rate_rad_s);
}

// GIVEN the default profile (3 deg compass bias + its slow part, 0.5 % DVL scale,
// currents up to ~0.3 m/s against 8 deg of command authority, GPS noise and
// outliers) WHEN 200 m legs at 0, 37, 90 and 180 deg are flown on seeds 1-3
// THEN each is finished, and its true path stays within a budget of the line:
// the same capture with every error off + the helm's dead-reckoning heading error
// over the leg
// (|bias| <= 3 + 3 x 0.5 deg: L sin 4.5 deg) + the drift the current wins over
// the command authority (<= 0.15 m/s for a leg's 135 s), + 3 x 2 m GPS at the dive.
TEST(SimLegs, DefaultProfileFollowsLegsOfAnyHeadingWithinTheDriftBudget) {
    const double len = 200.0;
    const double capture_m = fly_leg(errors_off(), 0.0, len).max_xte_m;
    for (uint64_t seed = 1; seed <= 3; ++seed)
        for (const double h : kHeadings) {
            sim::SimParams p;
            p.seed = seed;
            const LegRun r = fly_leg(p, h, len);
            const double budget = capture_m + len * std::sin(4.5 * kDeg) +
                                  0.15 * len / p.speed_mps + 3.0 * p.gps_noise_std_m;
            std::printf("default, seed %d, %5.1f deg: end %.1f m (along %+.1f), max |xte| "
                        "%.1f m, second half %.1f m (budget %.1f m)\n",
                        static_cast<int>(seed), h, r.end_error_m, r.end_along_m, r.max_xte_m,
                        r.settled_xte_m, budget);
            EXPECT_TRUE(r.finished) << h << " deg, seed " << seed;
            EXPECT_LT(r.max_xte_m, budget) << h << " deg, seed " << seed;
            EXPECT_LT(r.end_error_m, budget) << h << " deg, seed " << seed;
        }
}

} // namespace
} // namespace cov::test
