// sim_core.hpp - seeded, deterministic AUV + sensor simulator (covsim's core).
//
// No I/O, no clock: time advances only through step_to(utime). The same seed
// and the same sequence of calls give bit-identical output (own xoshiro256**
// generator and Box-Muller normals, independent streams per sensor, so that
// e.g. turning GPS outliers on does not change the DVL noise).
//
// Vehicle: constant speed through water, heading rate limited, heading loop
// closed on the (biased) compass, line-of-sight guidance on the helm's own
// dead reckoning (DVL + compass, reset at each GPS fix) with a limited
// correction angle ("command authority"). Currents: constant (world) + a
// component across the commanded track + first-order Gauss-Markov variation.
// So the true path drifts from the planned line by compass bias, scale error
// and current, tens of metres over a 200 m track, as in the paper.
//
// Helm cycle per track: surfaced at the end of the previous track for
// surface_time_s (GPS at gps_rate_hz), transit on the surface to the start if
// farther than capture_radius_m, dive, follow the line, surface at its end.
// Frames: see cov/common/samples.hpp.
#ifndef COV_SIM_SIM_CORE_HPP
#define COV_SIM_SIM_CORE_HPP

#include <cstdint>
#include <string>
#include <vector>

#include "cov/common/core_status.hpp"
#include "cov/common/geo.hpp"
#include "cov/common/samples.hpp"

namespace cov::sim {

/** All simulator parameters ([sim] table of libcov.toml). Units in the names. */
struct SimParams {
    uint64_t seed = 1;                      ///< RNG seed
    int64_t start_utime = 1700000000000000; ///< simulation start, us
    double step_hz = 50.0;          ///< integration rate, Hz (sensor periods must be multiples)
    GeoOrigin origin;               ///< local frame origin ([origin] table)
    double start_x_m = 0.0;         ///< initial position east, m
    double start_y_m = 0.0;         ///< initial position north, m
    double start_heading_rad = 0.0; ///< initial true heading, rad

    // vehicle and helm
    double speed_mps = 1.5;                       ///< survey speed through water, m/s
    double max_turn_rate_rad_s = deg2rad(6.0);    ///< turn-rate limit, rad/s
    double heading_gain_per_s = 0.4;              ///< heading loop gain: rate = gain * error
    double los_lookahead_m = 60.0;                ///< line-of-sight lookahead distance, m
    double los_max_correction_rad = deg2rad(8.0); ///< command authority: max |LOS correction|, rad
    double capture_radius_m = 5.0;                ///< start-point capture radius, m
    double surface_time_s = 10.0;                 ///< time at the surface after each track, s
    double dive_depth_m = 5.0;                    ///< depth while on track, m

    // currents (local frame)
    double current_east_mps = 0.10; ///< constant current, east, m/s
    double current_north_mps = 0.0; ///< constant current, north, m/s
    double current_cross_track_mps =
        0.12;                          ///< extra current to starboard of the commanded track, m/s
    double current_var_std_mps = 0.05; ///< slowly varying part, 1-sigma per axis, m/s
    double current_tau_s = 300.0;      ///< its correlation time, s

    // DVL (true velocity over ground = dvl_scale * measured)
    double dvl_rate_hz = 5.0;              ///< ping rate, Hz
    double dvl_noise_std_mps = 0.02;       ///< white noise per component, m/s
    double dvl_scale = 1.005;              ///< constant scale factor
    double dvl_scale_random_std = 0.0;     ///< extra per-seed random scale, 1-sigma
    double dvl_dropout_rate_per_s = 0.005; ///< dropout onset rate, 1/s
    double dvl_dropout_mean_s = 4.0;       ///< mean dropout duration (exponential), s

    // compass (measured = true + bias + noise)
    double heading_rate_hz = 10.0;               ///< compass rate, Hz
    double compass_noise_std_rad = deg2rad(0.5); ///< white noise, rad
    double compass_bias_rad = deg2rad(3.0);      ///< constant bias, rad
    double compass_bias_random_std_rad = 0.0; ///< extra per-seed random constant bias, 1-sigma rad
    double compass_bias_var_std_rad =
        deg2rad(0.5);                  ///< slowly varying bias (Gauss-Markov), 1-sigma rad
    double compass_bias_tau_s = 600.0; ///< its correlation time, s

    // GPS (only while surfaced)
    double gps_rate_hz = 1.0;         ///< fix rate at the surface, Hz
    double gps_noise_std_m = 2.0;     ///< white noise per axis, m
    double gps_outlier_prob = 0.03;   ///< probability that a fix is an outlier
    double gps_outlier_min_m = 30.0;  ///< outlier offset, min, m
    double gps_outlier_max_m = 200.0; ///< outlier offset, max, m

    double truth_rate_hz = 10.0;       ///< TRUTH rate, Hz
    double vehicle_heartbeat_hz = 1.0; ///< VEHICLE heartbeat rate, Hz

    // default scenario: lawnmower over a box (the paper: ~200 m x 300 m, 200 m tracks)
    double box_x_m = 0.0;          ///< box south-west corner, east, m
    double box_y_m = 0.0;          ///< box south-west corner, north, m
    double box_width_m = 300.0;    ///< east extent, m
    double box_height_m = 200.0;   ///< north extent = track length, m
    double track_spacing_m = 30.0; ///< lawnmower leg spacing, m

    // ---- realistic-profile models (sim_profiles.hpp). Every default below
    // turns its model off, so that the default profile emits what it always
    // did; their random draws come from streams of their own.
    std::string profile = "default"; ///< name of the profile these defaults came from

    // depth: DEPTH at depth_rate_hz (all profiles), true depth + white noise
    double depth_rate_hz = 1.0;      ///< DEPTH rate, Hz
    double depth_noise_std_m = 0.05; ///< white noise of the depth sensor, 1-sigma m
    double water_depth_m = 10.0;     ///< seabed depth (DVL altitude = water depth - depth), m
    double descent_rate_mps = 0.0;   ///< > 0: depth ramps 0 -> dive_depth_m on track, m/s
    double ascent_rate_mps = 0.0;    ///< > 0: and back to 0 before the track end, m/s

    // surface intervals: > 0 draws each interval uniform in [surface_time_s, this]
    double surface_time_max_s = 0.0; ///< s (0: every interval is surface_time_s)

    // compass, per seed: bias(psi) = b0 + b1 cos psi + b2 sin psi (+ the slow part)
    double compass_bias_abs_min_rad = 0.0;  ///< b0 += sign * U[min, max] (max 0: off), rad
    double compass_bias_abs_max_rad = 0.0;  ///< rad
    double compass_deviation_max_rad = 0.0; ///< amplitude of b1 cos + b2 sin: U[0, max], rad

    // DVL, per seed
    double dvl_scale_err_min = 0.0;    ///< dvl_scale += sign * U[min, max] (max 0: off)
    double dvl_scale_err_max = 0.0;    ///< (fraction, e.g. 0.08 = 8 %)
    double dvl_misalign_max_rad = 0.0; ///< DVL frame yawed by U[-max, max] from the compass', rad
    double dvl_period_min_s = 0.0;     ///< > 0: ping period U[min, max] per seed (replaces
    double dvl_period_max_s = 0.0;     ///< dvl_rate_hz), rounded to the integration step, s
    // DVL bottom-lock losses (beside the short dropouts above)
    double dvl_long_dropout_rate_per_s = 0.0; ///< onset rate, 1/s (0: off)
    double dvl_long_dropout_min_s = 10.0;     ///< duration U[min, max], s
    double dvl_long_dropout_max_s = 60.0;     ///< s
    // DVL at the surface: per surfacing, with probability p it keeps reporting
    // bottom lock with its velocity rotated by sign * U[min, max]; otherwise no lock
    bool dvl_surface_faults = false;      ///< false: truthful at the surface (default)
    double dvl_surface_lock_prob = 0.0;   ///< p
    double dvl_surface_rot_min_rad = 0.0; ///< rad
    double dvl_surface_rot_max_rad = 0.0; ///< rad

    // GPS after a dive: fixes go on until the depth passes U[min, max] (drawn per
    // dive); they repeat the position at the dive (+ noise), flagged as outliers
    double gps_submerged_depth_min_m = 0.0; ///< m
    double gps_submerged_depth_max_m = 0.0; ///< m (0: no fix once dived)

    // sensor clocks: DVL, compass and GPS stamps = true time + a constant offset
    // U[-max, max] per sensor and seed + U[-jitter, jitter] per message
    double clock_offset_max_s = 0.0; ///< s
    double clock_jitter_max_s = 0.0; ///< s

    // injected faults (off by default), to exercise covnav's recovery: the fixes of
    // one surfacing all offset east (a receiver that jumped), and a compass step
    double fault_gps_offset_m = 0.0;      ///< offset of those fixes, m (0: off)
    int fault_gps_surfacing = 2;          ///< which surfacing: n-th after a track (>= 1)
    double fault_compass_step_rad = 0.0;  ///< the compass error steps by this (0: off), rad
    double fault_compass_step_at_s = 0.0; ///< that many seconds after the start, s
};

/** Throws cov::ConfigError naming the first bad field. */
void validate(const SimParams &p);

/** The fixed lawnmower over the configured box (N-S legs, first leg at box_x_m). */
std::vector<TrackCommand> lawnmower_tracks(const SimParams &p);

/** Receiver of simulator output. Called from step_to(), in simulation-step
 *  order; within one step: heading, DVL, vehicle, GPS, depth, truth. A sensor
 *  with a clock offset stamps its samples with its own clock (utime may then
 *  differ from the step's time, and from the other sensors'). Default: ignore. */
class SimSink {
  public:
    virtual ~SimSink() = default;
    virtual void on_heading(const HeadingSample &) {}
    virtual void on_dvl(const DvlSample &) {}
    virtual void on_vehicle(const VehicleSample &) {}
    /** is_outlier: the fix is not of the vehicle's position now (an outlier,
     *  or a stale fix after the antenna went under). */
    virtual void on_gps(const GpsSample &, bool /*is_outlier*/) {}
    virtual void on_depth(const DepthSample &) {}
    virtual void on_truth(const TruthSample &) {}
};

/** Counters. */
struct SimCounters {
    int64_t dvl = 0, heading = 0, gps = 0, gps_outliers = 0, dvl_dropout_pings = 0;
    int64_t tracks_received = 0, tracks_rejected = 0, tracks_completed = 0;
    int64_t depth = 0, gps_submerged = 0, dvl_surface_fault_pings = 0, gps_fault_fixes = 0;
};

/** Sensor clocks with an offset (index of SimTrueErrors::clock_offset_us). */
enum SimClock { kClockDvl = 0, kClockCompass = 1, kClockGps = 2, kClockCount = 3 };

/** The errors drawn per seed (truth for tests and evaluation; TRUTH carries the
 *  total compass error and the DVL scale). */
struct SimTrueErrors {
    double compass_b0_rad = 0.0;   ///< constant compass bias (without the slow part), rad
    double compass_b1_rad = 0.0;   ///< deviation: coefficient of cos(true heading), rad
    double compass_b2_rad = 0.0;   ///< deviation: coefficient of sin(true heading), rad
    double dvl_scale = 1.0;        ///< true velocity = dvl_scale * measured
    double dvl_misalign_rad = 0.0; ///< DVL frame yaw relative to the compass' (+ clockwise), rad
    int64_t dvl_period_us = 0;     ///< ping period, us
    int64_t clock_offset_us[kClockCount] = {0, 0, 0}; ///< sensor stamp - true time, us
};

/** xoshiro256** with Box-Muller normals: same numbers on every platform. */
class Rng {
  public:
    explicit Rng(uint64_t seed);
    uint64_t next();
    double uniform(); ///< [0, 1)
    double normal();  ///< N(0, 1)
  private:
    uint64_t s_[4];
    bool have_spare_ = false;
    double spare_ = 0.0;
};

class Sim {
  public:
    /** Throws cov::ConfigError on bad parameters (start-up only); nothing else throws. */
    explicit Sim(const SimParams &p);

    /**
     * Command the next track. It replaces any pending track; the current track
     * (if any) is finished first. track_id < 0 cancels the pending track.
     * Refuses (counted, nothing changes) non-finite, degenerate or too fast tracks.
     */
    Input command_track(const TrackCommand &t);

    /** Advance to `utime` (us) in fixed steps, emitting due samples to `sink`. */
    void step_to(int64_t utime, SimSink &sink);

    int64_t utime() const { return t_us_; }
    TruthSample truth() const;
    VehicleMode mode() const { return mode_; }
    int64_t track_id() const { return track_.track_id; }
    bool idle() const; ///< surfaced, surface time elapsed, nothing pending
    const SimCounters &counters() const { return counters_; }
    const SimParams &params() const { return p_; }
    const LocalFrame &frame() const { return frame_; }
    const SimTrueErrors &true_errors() const { return err_; }
    double depth_m() const { return depth_; }                   ///< true depth now, m
    int64_t surface_interval_us() const { return surface_us_; } ///< current/last one, us
    bool dvl_surface_lock() const { return surf_lock_; }        ///< this surfacing's DVL fault

  private:
    void draw_per_seed_errors();
    void begin_surface_interval(bool draw_length);
    void step_once(SimSink &sink);
    int helm(VehicleEvent *events);
    void update_depth(double dt);
    void emit_heading(SimSink &sink);
    void emit_dvl(double ve, double vn, SimSink &sink);
    void emit_gps(SimSink &sink);
    void emit_depth(SimSink &sink);
    void emit_vehicle(VehicleEvent ev, SimSink &sink);
    bool dvl_long_dropout();
    void current(double *ce, double *cn) const;
    double desired_heading() const;
    double compass_noise_free() const; ///< what the compass reads now without its noise
    double compass_fault_rad() const;  ///< the injected compass step now (0 before it)
    double track_length_m() const;
    double along_track_m() const; ///< helm's dead-reckoned progress along the track
    int64_t stamp(SimClock c);    ///< a sensor's clock now (offset + jitter)

    SimParams p_;
    LocalFrame frame_;
    Rng rng_dvl_, rng_compass_, rng_gps_, rng_env_;
    // profile models: own streams, drawn from only when their model is on
    Rng rng_seed_errors_, rng_surface_, rng_dvl_long_, rng_depth_;
    Rng rng_jitter_[kClockCount];
    int64_t step_us_;
    int64_t t_us_;
    int64_t n_step_ = 0;
    int64_t dvl_every_, heading_every_, gps_every_, truth_every_, heartbeat_every_, depth_every_;

    // true state
    double x_, y_, psi_;
    double depth_ = 0.0;
    double speed_cmd_ = 0.0;
    double cur_gm_e_ = 0.0, cur_gm_n_ = 0.0;
    double bias_const_, bias_gm_ = 0.0;
    double dvl_scale_;
    SimTrueErrors err_;
    int64_t dropout_until_us_ = -1;
    int64_t long_dropout_until_us_ = -1;
    bool long_dropout_over_ = true;
    int64_t surface_us_ = 0;             // length of the current surface interval
    bool surf_lock_ = false;             // this surfacing: DVL keeps a (wrong) lock
    double surf_rot_ = 0.0;              // and its rotation, rad
    double gps_cutoff_m_ = 0.0;          // this dive: stale fixes until this depth
    double dive_x_ = 0.0, dive_y_ = 0.0; // true position at the dive
    double dive_max_depth_m_ = 0.0;      // deepest so far in this dive

    // helm
    VehicleMode mode_ = VehicleMode::kSurfaced;
    bool transit_ = false;
    int64_t surfaced_at_us_;
    TrackCommand track_; // current (or last) track; track_id -1 none
    TrackCommand pending_;
    bool has_pending_ = false;
    bool track_done_ = true; // true: no track taken, or the current one finished
    double dr_x_, dr_y_;     // helm dead reckoning
    int64_t dr_last_us_ = -1;
    double dr_last_ve_ = 0.0, dr_last_vn_ = 0.0;
    double last_compass_ = 0.0;

    SimCounters counters_;
};

} // namespace cov::sim

#endif // COV_SIM_SIM_CORE_HPP
