// nav_core.hpp - covnav's estimator core: EKF on DVL + compass dead reckoning,
// chi-square gated GPS updates, RTS smoothing of the window since the previous
// fix, and an online consistency monitor that only ever makes it less
// confident. No I/O, no clock (time only from sample utimes), no globals.
// After construction, add_*() neither allocate nor throw.
//
// State (indices in StateIndex, step_window.hpp, the one place they are defined):
//   x_m, y_m       position east / north in the local frame, m
//   bias_rad       constant heading error b0 (compass bias minus DVL-compass
//                  misalignment: the two rotate the DVL velocity alike and only
//                  their difference is observable from GPS), rad
//   dev_cos_rad,   heading-dependent compass deviation (hard / soft iron):
//   dev_sin_rad    error(psi_c) = b0 + b1 cos psi_c + b2 sin psi_c, rad
//   scale          DVL scale factor: true velocity = scale * measured, 1
// Process (per DVL ping, dt = time since the previous step):
//   psi = psi_c - error(psi_c);  v = scale * R(psi) * u_body;  x += v dt
//   The process noise Q (DVL white noise, compass noise through dv/dpsi, a
//   position random walk, the state random walks, and during DVL dropouts a
//   fully-correlated velocity error) is multiplied by the NIS monitor's
//   inflation factor (nis_monitor.hpp), >= 1.
// Surface: while the vehicle is at the surface the DVL is not trusted to
//   calibrate (a glider's DVL reports bottom lock with velocities 50 deg off
//   while it drifts): its velocity moves the estimate with a correlated error
//   of surface_drift_std_mps since the last fix, and teaches the heading-error
//   and scale states nothing (dvl_at_surface = true restores the dived model).
// GPS: z = (x, y) from lat/lon via GeographicLib LocalCartesian; innovation
//   test ratio = NIS / gate_chi2 (2 dof); accepted iff ratio <= 1 (PX4 EKF2
//   style). A fix while dived (VEHICLE mode, or depth > gps_max_depth_m) is
//   refused. reset_fixes consecutive gated fixes that agree with each other
//   re-initialise the position on GPS (PX4 EKF2's reset to GPS); the window
//   that contains the jump is published with the jump added to its covariance.
// VEHICLE modes: MODE_ON_TRACK = dived; MODE_SURFACED = at the surface;
//   MODE_IDLE = its depth_m decides (dived iff deeper than gps_max_depth_m).
//   A DEPTH sample fresher than depth_timeout_s, and newer than the helm's
//   latest surfacing, deeper than gps_max_depth_m means dived whatever the
//   mode says.
// Frames: see cov/common/samples.hpp.
#ifndef COV_NAV_NAV_CORE_HPP
#define COV_NAV_NAV_CORE_HPP

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "cov/common/core_status.hpp"
#include "cov/common/geo.hpp"
#include "cov/common/samples.hpp"
#include "covnav/nis_monitor.hpp"
#include "covnav/step_window.hpp"

namespace cov::nav {

/** Filter status (values equal cov::nav_t STATUS_*). */
enum class NavStatus : int8_t { kUninitialised = 0, kDeadReckoning = 1, kAided = 2, kDvlLost = 3 };

/** All estimator parameters ([nav] table). Units in the names. */
struct NavParams {
    double dvl_noise_std_mps = 0.02;               ///< DVL 1-sigma per component when fom <= 0, m/s
    double dvl_noise_floor_mps = 0.005;            ///< lower bound on the DVL 1-sigma used, m/s
    double heading_noise_std_rad = deg2rad(0.5);   ///< compass 1-sigma when std <= 0, rad
    double heading_noise_floor_rad = deg2rad(0.2); ///< lower bound on the compass 1-sigma, rad
    double heading_timeout_s = 1.0; ///< older heading counts as stale (or 2.5 periods)
    double stale_heading_std_rad = deg2rad(10.0); ///< compass 1-sigma used when stale, rad
    double gps_noise_std_m = 2.0;                 ///< GPS 1-sigma per axis when h_std <= 0, m
    double gps_noise_floor_m = 1.5;               ///< lower bound on the GPS 1-sigma used, m
    double gps_gate_chi2 = 13.8155;               ///< innovation gate, chi-square 2 dof (99.9 %)
    double gps_max_lag_s = 0.5;              ///< a fix older than the filter by more is refused
    double gps_max_depth_m = 0.5;            ///< a fix while deeper is refused, m
    double depth_timeout_s = 10.0;           ///< an older depth counts as unknown, s
    double init_bias_std_rad = deg2rad(5.0); ///< initial constant heading-error 1-sigma, rad
    double init_deviation_std_rad = deg2rad(3.0); ///< initial 1-sigma of b1 and b2, rad
    double init_scale_std = 0.10;                 ///< initial DVL-scale 1-sigma
    double misalignment_std_rad = deg2rad(1.0);   ///< DVL-compass misalignment 1-sigma, rad
    double bias_rw_rad_per_sqrt_s = 7e-4;         ///< b0 random walk, rad/sqrt(s)
    double deviation_rw_rad_per_sqrt_s = 1e-5;    ///< b1, b2 random walk, rad/sqrt(s)
    double scale_rw_per_sqrt_s = 1e-5;            ///< DVL-scale random walk, 1/sqrt(s)
    double pos_rw_m_per_sqrt_s = 0.02;            ///< position random walk (unmodelled), m/sqrt(s)
    double dvl_timeout_s = 1.0;          ///< no valid DVL for longer = dropout (or 2.5 periods)
    double period_timeout_factor = 2.5;  ///< timeouts are at least this many observed periods
    double dropout_vel_std_mps = 0.2;    ///< velocity error during dropouts, m/s (correlated)
    double surface_drift_std_mps = 0.25; ///< DVL velocity error at the surface (correlated), m/s
    /// 1-sigma of the vehicle's through-water speed relative to the helm's
    /// commanded speed, applied to a speed or heading change during a dropout
    double helm_speed_rel_std = 0.2;
    /// change of the water current (random walk), m/s/sqrt(s)
    double current_rw_mps_per_sqrt_s = 0.01;
    /// 1-sigma of the current before the first dived ping, per axis, m/s
    double current_init_std_mps = 0.5;
    /// 1-sigma of the difference between the current at depth and the drift at
    /// the surface (wind, shear), added at every dive and every surfacing, m/s
    double current_change_std_mps = 0.25;
    bool dvl_at_surface = false;      ///< trust DVL pings while at the surface
    double max_speed_mps = 5.0;       ///< faster DVL measurement is refused, m/s
    double max_dvl_gap_s = 60.0;      ///< a longer gap between DVL pings is refused, s
    double nav_rate_hz = 5.0;         ///< NAV output rate (in message time), Hz
    double trajectory_rate_hz = 5.0;  ///< sample rate of NAV_TRAJECTORY, Hz
    double window_merge_s = 30.0;     ///< a fix within this of the previous extends its window, s
    double window_republish_s = 10.0; ///< an open window is re-published at most this often, s
    double aided_timeout_s = 30.0;    ///< status AIDED for this long after a fix, s
    int64_t window_capacity = 8192;   ///< filter steps kept for smoothing (longer dives: merged)
    double min_dive_s = 60.0;     ///< a window this long or longer is a dive for the NIS monitor, s
    int nis_window = 10;          ///< surfacings the NIS monitor remembers
    double nis_confidence = 0.8;  ///< level of its upper confidence bound
    double nis_prior_count = 5.0; ///< consistent pseudo-surfacings in its prior
    double max_inflation = 100.0; ///< cap on the inflation factor
    int reset_fixes = 3;          ///< consecutive agreeing gated fixes that reset to GPS
    /// Mutually consistent GPS fixes needed to initialise: a single fix may be one
    /// of the receiver's outliers (30-200 m off), and a filter initialised on it
    /// then gates out every true fix.
    int init_fixes = 3;
};

/** Throws cov::ConfigError naming the first bad field. */
void validate(const NavParams &p);

/** Why an input was refused. */
enum class Reject : int8_t {
    kNone = 0,
    kNonFinite,
    kTimeBackwards,
    kAbsurdValue,
    kNoFix,
    kWhileDived,
    kGate,
    kNoHeading,
    kNotInitialised,
    kTimeGap
};
const char *reject_str(Reject r);

/** The filter's verdict on a GPS fix (the base of GpsResult). */
struct InputResult {
    bool accepted = false; ///< used by the filter
    Reject reason = Reject::kNone;
};

/** What became of a GPS fix (the navigation report's "outcome"). */
enum class FixOutcome : int8_t {
    kAccepted = 0,
    kGated = 1,
    kReset = 2,
    kRefused = 3,
    kPending = 4
};
const char *fix_outcome_str(FixOutcome o);

/** Outcome of one GPS fix (PX4 EKF2-style innovation reporting). */
struct GpsResult : InputResult {
    double test_ratio = -1.0;          ///< NIS / gate_chi2 (<= 1 passes), -1 when not tested
    double nis = -1.0;                 ///< normalised innovation squared, 2 dof, -1 when not tested
    double innov_e_m = 0.0;            ///< innovation east, m
    double innov_n_m = 0.0;            ///< innovation north, m
    double pred_cov[4] = {0, 0, 0, 0}; ///< predicted position covariance before the fix, m^2
    double r_m2 = 0.0;                 ///< fix variance per axis used, m^2
    double fix_x_m = 0.0, fix_y_m = 0.0; ///< the fix in the local frame, m
    bool initialised = false;            ///< this fix initialised the filter
    bool surfacing = false;              ///< the first fix after a dive (fed to the NIS monitor)
    FixOutcome outcome = FixOutcome::kRefused;
    double inflation = 1.0; ///< inflation factor after this fix
};

/** Filtered estimate (-> cov::nav_t). */
struct NavEstimate {
    int64_t utime = 0;             ///< us
    StateVec x = StateVec::Zero(); ///< state, StateIndex units
    StateMat P = StateMat::Zero(); ///< covariance
    double heading_rad = 0.0;      ///< compass - heading error, rad cw from north
    double heading_var_rad2 = 0.0; ///< compass noise + heading-error + misalignment var, rad^2
    double vel_east_mps = 0.0;     ///< m/s
    double vel_north_mps = 0.0;    ///< m/s
    NavStatus status = NavStatus::kUninitialised;
    int64_t last_fix_utime = 0; ///< us (0: none)
    int64_t window_id = 0;      ///< id a fix now would publish
};

/** One smoothed pose (-> cov::nav_sample_t). */
struct PoseSample {
    int64_t utime = 0;                ///< us
    double x_m = 0.0;                 ///< east, m
    double y_m = 0.0;                 ///< north, m
    double heading_rad = 0.0;         ///< bias-corrected, rad
    double pos_cov[4] = {0, 0, 0, 0}; ///< row-major 2x2 of (x, y), m^2
    double heading_var_rad2 = 0.0;    ///< rad^2
};

/** A smoothed window (-> cov::nav_trajectory_t). `samples` is valid during the callback;
 *  none (n_samples 0, smoothed false): the window is void, it ended in a reset. */
struct Trajectory {
    int64_t utime = 0;
    int64_t window_id = 0;
    int64_t window_start_utime = 0;
    int64_t window_end_utime = 0;
    bool smoothed = true;
    double fix_x_m = 0.0, fix_y_m = 0.0, fix_test_ratio = 0.0;
    const PoseSample *samples = nullptr;
    int n_samples = 0;
};

/** Receiver of the core's outputs; called from inside add_*(). */
class NavSink {
  public:
    virtual ~NavSink() = default;
    virtual void on_nav(const NavEstimate &) {}
    virtual void on_trajectory(const Trajectory &) {}
    /** Every GPS fix that reached the filter (not the malformed ones), with its outcome. */
    virtual void on_fix(const GpsSample &, const GpsResult &) {}
};

struct NavCounters {
    int64_t dvl_accepted = 0, dvl_rejected = 0, dvl_dropouts = 0, dvl_ignored = 0;
    int64_t dvl_surface = 0; ///< pings at the surface used without calibration (dvl_at_surface off)
    int64_t heading_accepted = 0, heading_rejected = 0;
    int64_t gps_accepted = 0, gps_rejected = 0, gps_invalid = 0;
    int64_t gps_refused_dived = 0; ///< of gps_invalid: fixes while dived (mode or depth)
    int64_t gps_init_pending = 0;  ///< fixes held as candidates until init_fixes agree
    int64_t depth_accepted = 0, depth_rejected = 0;
    int64_t vehicle_msgs = 0, windows_published = 0;
    int64_t vehicle_rejected = 0;   ///< unknown mode or implausible stamp
    int64_t window_merges = 0;      ///< dives longer than the window: steps merged (never dropped)
    int64_t resets = 0;             ///< re-initialisations on GPS after a lock-out
    int64_t surfacings = 0;         ///< fixes fed to the NIS monitor
    int64_t surfacings_in_band = 0; ///< of those: NIS inside the 95 % band of chi2(2)
    double last_gps_test_ratio = -1.0;
    bool last_gps_accepted = false;
    int64_t last_gps_utime = 0;
    double last_surfacing_nis = -1.0;
    double dvl_period_s = 0.0;                ///< observed DVL ping period (median of recent), s
    double heading_period_s = 0.0;            ///< observed compass period, s
    bool dvl_rate_contradicts_config = false; ///< observed period > dvl_timeout_s
    bool heading_rate_contradicts_config = false; ///< observed period > heading_timeout_s
};

/** Median of the last few intervals between a sensor's stamps. No allocation. */
class PeriodMonitor {
  public:
    void add(int64_t utime);
    double period_s() const { return period_s_; }

  private:
    static constexpr int kN = 15;
    double dt_[kN] = {};
    int n_ = 0, next_ = 0;
    int64_t last_ = 0;
    double period_s_ = 0.0;
};

class NavCore {
  public:
    /** Throws cov::ConfigError on bad parameters (start-up only). Nothing else throws.
     *  Every add_*() returns a cov::Input (core_status.hpp): a refused input is
     *  counted and leaves the state unchanged; its reason is a static string. */
    NavCore(const NavParams &p, const GeoOrigin &origin);

    /** One DVL ping: predicts to its time. Emits NAV to `sink` (may be NULL) when due.
     *  Before initialisation (or the first heading) a ping is taken and held. */
    Input add_dvl(const DvlSample &s, NavSink *sink);
    /** One compass heading: stored for the next prediction. */
    Input add_heading(const HeadingSample &s);
    /** One GPS fix: init_fixes agreeing fixes initialise; later fixes are gated; an
     *  accepted fix closes (or extends) the window and emits its smoothed trajectory.
     *  Refused: malformed, stale or taken while dived (the last also goes to on_fix).
     *  Taken fixes report their outcome (accepted, pending, gated, reset) in on_fix. */
    Input add_gps(const GpsSample &s, NavSink *sink);
    /** Vehicle state: decides dived / surfaced (see the header comment). */
    Input add_vehicle(const VehicleSample &s);
    /** Depth below the surface. */
    Input add_depth(const DepthSample &s);

    bool initialised() const { return initialised_; }
    NavEstimate estimate() const;
    const NavCounters &counters() const { return counters_; }
    const StateVec &state() const { return x_; }
    const StateMat &covariance() const { return P_; }
    int64_t utime() const { return t_us_; }
    const NavParams &params() const { return p_; }
    const LocalFrame &frame() const { return frame_; }
    /** The process-noise inflation factor in use, >= 1. */
    double inflation() const { return nis_.factor(); }
    /** Mean NIS of the surfacings the monitor remembers. */
    double recent_nis() const { return nis_.mean_nis(); }
    bool dived(int64_t utime) const;

  private:
    struct PendingFix {
        int64_t utime;
        double x_m, y_m, var_m2;
    };

    /** World velocity integrated over one step, and its part per unit DVL scale. */
    struct StepVelocity {
        double ve = 0.0, vn = 0.0; ///< m/s
        double re = 0.0, rn = 0.0; ///< d(ve, vn)/d(scale), m/s
    };
    StepVelocity step_velocity(bool dvl_valid, double psi) const;
    double helm_var_rate(double psi) const;
    double correlated_var(bool surface, double dt, double var_rate);
    void note_current(double psi);
    bool helm_model(bool dvl_valid) const { return !dvl_valid && helm_speed_known_; }
    void predict_helm(bool surface, double dt, double psi, double psi_var, StateMat *F,
                      Eigen::Matrix2d *Qp);
    void predict_dvl(bool surface, bool dvl_valid, double dvl_var, double dt, double psi_var,
                     const StepVelocity &v, StateMat *F, Eigen::Matrix2d *Qp);
    void predict_current(bool surface, bool dvl_valid, double dvl_var, double dt, double psi,
                         double psi_var, StateMat *F, StateVec *xp, StateMat *Q);
    bool at_surface(int64_t utime) const;
    void predict(int64_t utime, bool dvl_valid, double dvl_var);
    void push_step(int64_t utime, const StateMat &F, const StateVec &x_pred,
                   const StateMat &P_pred);
    void emit_window(const GpsResult &r, NavSink *sink);
    void maybe_flush_window(NavSink *sink);
    void emit_void_window(const GpsResult &r, NavSink *sink);
    void publish_window(const GpsResult &r, int n, NavSink *sink);
    bool locked_out() const;
    void maybe_emit_nav(NavSink *sink);
    double heading_var_now(int64_t utime) const;
    double heading_error(const StateVec &x, double psi_c) const;
    double heading_error_var(const StateMat &P, double psi_c) const;
    double dvl_timeout_s() const;
    bool agree(const PendingFix &a, const PendingFix &b) const;
    Reject check_gps(const GpsSample &g, double *zx, double *zy) const;
    Reject check_dvl(const DvlSample &d);
    GpsResult init_on(const GpsSample &g, double zx, double zy, double var, NavSink *sink);
    void initialise(int64_t utime, double zx, double zy, double var);
    GpsResult update(const GpsSample &g, double zx, double zy, double var, NavSink *sink);
    void reset_to_gps(double zx, double zy, double var, GpsResult *r, NavSink *sink);
    bool begin_window_if_due(int64_t prev_fix, int64_t utime);

    NavParams p_;
    LocalFrame frame_;
    bool initialised_ = false;
    std::vector<PendingFix> init_fixes_;  ///< candidate fixes before initialisation
    std::vector<PendingFix> gated_fixes_; ///< consecutive gated fixes (reset candidates)
    StateVec x_ = StateVec::Zero();
    StateMat P_ = StateMat::Zero();
    int64_t t_us_ = 0; // filter time, us

    // inputs
    bool have_heading_ = false;
    int64_t heading_utime_ = 0;
    double heading_rad_ = 0.0, heading_var_ = 0.0;
    int64_t last_dvl_utime_ = 0;
    bool have_dvl_ = false;
    double u_fwd_ = 0.0, u_stb_ = 0.0; // last valid body velocity, m/s
    // the helm's through-water velocity at the last valid dived ping (world frame), m/s
    double through_water_e_mps_ = 0.0, through_water_n_mps_ = 0.0;
    bool current_phase_surface_ = true; // the phase the current state was last predicted in
    bool held_ping_dived_ = false;      // the held body velocity is from a dived ping
    double helm_speed_mps_ = 0.0;       // VEHICLE speed_mps, commanded through water
    bool helm_speed_known_ = false;     // the helm has reported a speed > 0
    double dvl_var_ = 0.0;              // its noise variance per component, (m/s)^2
    bool gap_candidate_ = false;        // a ping after a long gap was seen
    int64_t gap_candidate_utime_ = 0;
    int64_t last_valid_dvl_utime_ = 0;
    double dropout_s_ = 0.0;    // current dropout duration, s
    bool surface_step_ = false; // the current dropout is a surface drift
    VehicleMode mode_ = VehicleMode::kSurfaced;
    bool have_mode_ = false;
    double vehicle_depth_m_ = 0.0;
    int64_t depth_utime_ = 0;    // 0: no depth yet
    int64_t surfaced_utime_ = 0; // the helm's latest surfacing (event or mode change)
    double depth_m_ = 0.0;
    double vel_e_ = 0.0, vel_n_ = 0.0;
    PeriodMonitor dvl_period_, heading_period_;

    // smoothing window
    StepWindow win_;
    int64_t window_id_ = 0;
    bool window_published_ = false;
    bool force_new_window_ = false; // after a reset: the next fix opens a new window
    int64_t last_fix_utime_ = 0;
    double window_factor_ = 1.0;  // largest inflation factor used since the latest fix
    int64_t last_emit_utime_ = 0; // closing fix of the latest publication
    bool emit_pending_ = false;   // an accepted fix not yet published (window_republish_s)
    GpsResult pending_fix_;
    std::vector<PoseSample> out_;
    std::vector<StateVec> xs_;
    std::vector<StateMat> Ps_;

    NisMonitor nis_;
    int64_t next_nav_utime_ = 0;
    NavCounters counters_;
};

} // namespace cov::nav

#endif // COV_NAV_NAV_CORE_HPP
