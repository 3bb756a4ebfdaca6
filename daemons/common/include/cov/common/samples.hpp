// samples.hpp - plain sensor / command samples shared by the simulator core,
// the navigation core and the daemon shells.
//
// Frames (project-wide, also written in lcmtypes/*.lcm):
//   local frame  x east, y north, metres from the configured lat/lon origin.
//   heading psi  radians, clockwise from north: body forward in the local frame
//                is (sin psi, cos psi), the starboard normal is (cos psi, -sin psi).
//   body frame   +forward along the nose, +starboard to the right.
// Time is int64_t utime, microseconds, always taken from the samples.
#ifndef COV_COMMON_SAMPLES_HPP
#define COV_COMMON_SAMPLES_HPP

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "libcov/pass.h"

namespace cov {

constexpr double kPi = 3.14159265358979323846;
constexpr double kUsPerS = 1e6;

/** Degrees to radians. Cannot fail. */
constexpr double deg2rad(double deg) {
    return deg * kPi / 180.0;
}
/** Radians to degrees. Cannot fail. */
constexpr double rad2deg(double rad) {
    return rad * 180.0 / kPi;
}
/** Wrap an angle to [-pi, pi). Non-finite in, non-finite out. */
inline double wrap_pi(double a) {
    if (!std::isfinite(a))
        return a;
    a = std::fmod(a + kPi, 2.0 * kPi);
    if (a < 0.0)
        a += 2.0 * kPi;
    return a - kPi;
}
/** Seconds between two utimes (b - a). Defined for any two values: where
 *  the integer difference would overflow (a corrupt stamp), it is taken in
 *  double precision instead, which keeps its sign and magnitude. */
constexpr double dt_s(int64_t a_utime, int64_t b_utime) {
    int64_t d = 0;
    if (__builtin_sub_overflow(b_utime, a_utime, &d))
        return (static_cast<double>(b_utime) - static_cast<double>(a_utime)) / kUsPerS;
    return static_cast<double>(d) / kUsPerS;
}

/** Latest message time a core accepts: 2^62 us, ~146,000 years after the epoch. */
constexpr int64_t kUtimeMax = int64_t{1} << 62;
/** A message time a core accepts: after the epoch and before kUtimeMax.
 *  utime <= 0 is what an unset stamp reads, and anything near INT64_MAX is a
 *  corrupt one; refusing both keeps every difference of two accepted stamps,
 *  and every accepted stamp plus a configured period, within int64_t. */
constexpr bool utime_plausible(int64_t utime) {
    return utime > 0 && utime < kUtimeMax;
}

/** DVL bottom-track ping (cov::dvl_t). */
struct DvlSample {
    int64_t utime = 0;          ///< time of the ping, us
    double forward_mps = 0.0;   ///< velocity over ground along body forward, m/s
    double starboard_mps = 0.0; ///< velocity over ground along body starboard, m/s
    double down_mps = 0.0;      ///< along body down, m/s (unused by the filter)
    bool valid = false;         ///< bottom lock on this ping
    double fom_mps = -1.0;      ///< 1-sigma per horizontal component, m/s (<= 0: default)
    double altitude_m = -1.0;   ///< range to seabed, m (< 0 unknown)
};

/** Compass heading (cov::heading_t). */
struct HeadingSample {
    int64_t utime = 0;        ///< us
    double heading_rad = 0.0; ///< measured compass heading (includes bias), rad cw from north
    double std_rad = -1.0;    ///< 1-sigma noise, rad (<= 0: default)
};

/** GPS fix (cov::gps_t). */
struct GpsSample {
    int64_t utime = 0;      ///< us
    double lat_deg = 0.0;   ///< WGS84 latitude, deg
    double lon_deg = 0.0;   ///< WGS84 longitude, deg
    double alt_m = 0.0;     ///< ellipsoidal height, m
    double h_std_m = -1.0;  ///< 1-sigma horizontal per axis, m (<= 0: default)
    int8_t fix_quality = 0; ///< 0 none, 1 GPS, 2 DGPS, 4 RTK (gps_t FIX_*)
    int16_t num_sats = 0;   ///< satellites used
};

/** Depth below the surface (cov::depth_t). */
struct DepthSample {
    int64_t utime = 0;    ///< us
    double depth_m = 0.0; ///< sensor depth below the surface, m, positive down
    double std_m = -1.0;  ///< 1-sigma, m (<= 0: unknown)
};

/** Helm events and modes (values equal cov::vehicle_t EVENT_* / MODE_*). */
enum class VehicleEvent : int8_t {
    kNone = 0,
    kTrackStarted = 1,
    kTrackFinished = 2,
    kSurfaced = 3,
    kDived = 4,
    kMissionDone = 5
};
enum class VehicleMode : int8_t { kSurfaced = 0, kOnTrack = 1, kIdle = 2 };

/** Vehicle state / event (cov::vehicle_t). */
struct VehicleSample {
    int64_t utime = 0;                         ///< us
    VehicleEvent event = VehicleEvent::kNone;  ///< what happened (kNone: heartbeat)
    VehicleMode mode = VehicleMode::kSurfaced; ///< current mode
    int64_t track_id = -1;                     ///< current / finished track (-1 none)
    double depth_m = 0.0;                      ///< m, positive down
    double speed_mps = 0.0;                    ///< commanded speed through water, m/s
};

/** Next-track command (cov::track_t). */
struct TrackCommand {
    int64_t utime = 0;       ///< us
    int64_t track_id = -1;   ///< -1 cancels the pending track
    double start_x_m = 0.0;  ///< east, m
    double start_y_m = 0.0;  ///< north, m
    double end_x_m = 0.0;    ///< east, m
    double end_y_m = 0.0;    ///< north, m
    double speed_mps = -1.0; ///< through water, m/s (<= 0: vehicle default)
    std::string reason;      ///< free text from the planner
};

/** Simulator ground truth (cov::truth_t). */
struct TruthSample {
    int64_t utime = 0;              ///< us
    double x_m = 0.0;               ///< east, m
    double y_m = 0.0;               ///< north, m
    double heading_rad = 0.0;       ///< true heading, rad cw from north
    double vel_east_mps = 0.0;      ///< over ground, m/s
    double vel_north_mps = 0.0;     ///< over ground, m/s
    double current_east_mps = 0.0;  ///< m/s
    double current_north_mps = 0.0; ///< m/s
    double compass_bias_rad = 0.0;  ///< measured - true heading, rad
    double dvl_scale = 1.0;         ///< true velocity = dvl_scale * measured
    double cross_track_m = 0.0;     ///< to the commanded line, + starboard of it, m
    int64_t track_id = -1;          ///< -1 none
};

/** One smoothed navigation window (cov::nav_trajectory_t), as the planner's
 *  sequencing and drift model use it. */
struct TrajectoryWindow {
    int64_t utime = 0;                      ///< publication time, us
    int64_t window_id = -1;                 ///< covnav's window number (-1 none)
    int64_t window_start_utime = 0;         ///< first smoothed pose, us
    int64_t window_end_utime = 0;           ///< last smoothed pose (the fix), us
    std::vector<cov_pose_sample_t> samples; ///< smoothed poses, local frame, m / rad / m^2
};

/** What the planner needs of a map publication (cov::coverage_status_t). */
struct CoverageStatusSample {
    int64_t utime = 0;           ///< time of the map state, us
    int64_t last_window_id = -1; ///< last smoothed window folded into the map (-1 none)
};

/** Mission state states (values equal cov::mission_t STATE_*). */
enum class MissionState : int8_t { kWaiting = 0, kTracking = 1, kDone = 2 };

/** The planner's report of a decision or of its state (cov::mission_t). */
struct MissionSample {
    int64_t utime = 0;              ///< time of the decision, us (message time)
    std::string planner, stop_rule; ///< PlanConfig names
    MissionState state = MissionState::kWaiting;
    int32_t tracks_done = 0;          ///< tracks commanded so far
    int64_t track_id = -1;            ///< track just commanded (-1 none)
    double offset_m = 0.0;            ///< its east offset d, m
    double benefit_bits = 0.0;        ///< B(d) of the chosen track, bits
    double predicted_area_mean = 0.0; ///< (33) predicted mean behind it
    double mean_confidence = 0.0;     ///< (17) left side of the map decided on
    double frac16 = 0.0;              ///< (16) left side of the map decided on
    double confident_mean = 0.0;      ///< lower bound of the mean at `confidence`
    double confidence = 0.0;          ///< that confidence
    bool met16 = false, met17 = false, done = false;
    double decision_ms = 0.0; ///< wall-clock, ms (set by the shell; 0 in logs)
    std::string reason;       ///< why this track / why done
};

} // namespace cov

#endif // COV_COMMON_SAMPLES_HPP
