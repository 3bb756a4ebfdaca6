#include "nav_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cov::nav {

namespace {

/// A reset whose jump would need a larger DVL scale error is a position fault.
constexpr double kMaxDvlScaleError = 0.5;

using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;
using Gain = Eigen::Matrix<double, kStateDim, 2>;

void require(bool ok, const char *field, const char *member, double value) {
    if (!ok)
        throw ConfigError(std::string("nav: invalid value of ") + field + " (" + member + " = " +
                          std::to_string(value) + ")");
}

/// The local frame, or ConfigError naming the bad origin.
LocalFrame make_frame(const GeoOrigin &origin) {
    try {
        return LocalFrame(origin);
    } catch (const std::invalid_argument &e) {
        throw ConfigError(std::string("nav: [origin] lat_deg ") + std::to_string(origin.lat_deg) +
                          ", lon_deg " + std::to_string(origin.lon_deg) + ": " + e.what());
    }
}

void symmetrize(StateMat *P) {
    *P = 0.5 * (*P + P->transpose());
}

/// Heading of a vector (east, north), rad clockwise from north.
double heading_of(const Vec2 &v) {
    return std::atan2(v(0), v(1));
}

} // namespace

const char *reject_str(Reject r) {
    switch (r) {
    case Reject::kNone:
        return "none";
    case Reject::kNonFinite:
        return "non-finite value";
    case Reject::kTimeBackwards:
        return "time went backwards";
    case Reject::kAbsurdValue:
        return "value out of range";
    case Reject::kNoFix:
        return "no GPS fix";
    case Reject::kWhileDived:
        return "GPS fix while dived";
    case Reject::kGate:
        return "innovation gate";
    case Reject::kNoHeading:
        return "no heading yet";
    case Reject::kNotInitialised:
        return "filter not initialised";
    case Reject::kTimeGap:
        return "time gap too large";
    }
    return "?";
}

const char *fix_outcome_str(FixOutcome o) {
    switch (o) {
    case FixOutcome::kAccepted:
        return "accepted";
    case FixOutcome::kGated:
        return "gated";
    case FixOutcome::kReset:
        return "reset";
    case FixOutcome::kRefused:
        return "refused";
    case FixOutcome::kPending:
        return "pending";
    }
    return "?";
}

namespace {
void validate_sensors(const NavParams &p) {
    require(p.dvl_noise_std_mps > 0.0 && p.dvl_noise_std_mps < 1.0, "dvl_noise_std_mps",
            "dvl_noise_std_mps", static_cast<double>(p.dvl_noise_std_mps));
    require(p.dvl_noise_floor_mps >= 0.0 && p.dvl_noise_floor_mps < 1.0, "dvl_noise_floor_mps",
            "dvl_noise_floor_mps", static_cast<double>(p.dvl_noise_floor_mps));
    require(p.heading_noise_std_rad > 0.0 && p.heading_noise_std_rad < 1.0, "heading_noise_std",
            "heading_noise_std_rad", static_cast<double>(p.heading_noise_std_rad));
    require(p.heading_noise_floor_rad >= 0.0 && p.heading_noise_floor_rad < 1.0,
            "heading_noise_floor", "heading_noise_floor_rad",
            static_cast<double>(p.heading_noise_floor_rad));
    require(p.heading_timeout_s > 0.0 && p.heading_timeout_s <= 60.0, "heading_timeout_s",
            "heading_timeout_s", static_cast<double>(p.heading_timeout_s));
    require(p.stale_heading_std_rad > 0.0 && p.stale_heading_std_rad <= kPi, "stale_heading_std",
            "stale_heading_std_rad", static_cast<double>(p.stale_heading_std_rad));
    require(p.gps_noise_std_m > 0.0 && p.gps_noise_std_m < 1000.0, "gps_noise_std_m",
            "gps_noise_std_m", static_cast<double>(p.gps_noise_std_m));
    require(p.gps_noise_floor_m >= 0.0 && p.gps_noise_floor_m < 1000.0, "gps_noise_floor_m",
            "gps_noise_floor_m", static_cast<double>(p.gps_noise_floor_m));
    require(p.gps_gate_chi2 > 0.0 && p.gps_gate_chi2 < 1e6, "gps_gate_chi2", "gps_gate_chi2",
            static_cast<double>(p.gps_gate_chi2));
    require(p.gps_max_lag_s >= 0.0 && p.gps_max_lag_s <= 10.0, "gps_max_lag_s", "gps_max_lag_s",
            static_cast<double>(p.gps_max_lag_s));
    require(p.gps_max_depth_m >= 0.0 && p.gps_max_depth_m <= 100.0, "gps_max_depth_m",
            "gps_max_depth_m", static_cast<double>(p.gps_max_depth_m));
    require(p.depth_timeout_s > 0.0 && p.depth_timeout_s <= 3600.0, "depth_timeout_s",
            "depth_timeout_s", static_cast<double>(p.depth_timeout_s));
}

void validate_model(const NavParams &p) {
    require(p.init_bias_std_rad > 0.0 && p.init_bias_std_rad <= kPi, "init_bias_std",
            "init_bias_std_rad", static_cast<double>(p.init_bias_std_rad));
    require(p.init_deviation_std_rad >= 0.0 && p.init_deviation_std_rad <= 0.5 * kPi,
            "init_deviation_std", "init_deviation_std_rad",
            static_cast<double>(p.init_deviation_std_rad));
    require(p.init_scale_std > 0.0 && p.init_scale_std < 0.5, "init_scale_std", "init_scale_std",
            static_cast<double>(p.init_scale_std));
    require(p.misalignment_std_rad >= 0.0 && p.misalignment_std_rad <= 0.5, "misalignment_std",
            "misalignment_std_rad", static_cast<double>(p.misalignment_std_rad));
    require(p.bias_rw_rad_per_sqrt_s > 0.0 && p.bias_rw_rad_per_sqrt_s < 0.1, "bias_rw",
            "bias_rw_rad_per_sqrt_s", static_cast<double>(p.bias_rw_rad_per_sqrt_s));
    require(p.deviation_rw_rad_per_sqrt_s >= 0.0 && p.deviation_rw_rad_per_sqrt_s < 0.1,
            "deviation_rw", "deviation_rw_rad_per_sqrt_s",
            static_cast<double>(p.deviation_rw_rad_per_sqrt_s));
    require(p.scale_rw_per_sqrt_s > 0.0 && p.scale_rw_per_sqrt_s < 0.1, "scale_rw",
            "scale_rw_per_sqrt_s", static_cast<double>(p.scale_rw_per_sqrt_s));
    require(p.pos_rw_m_per_sqrt_s > 0.0 && p.pos_rw_m_per_sqrt_s < 10.0, "pos_rw",
            "pos_rw_m_per_sqrt_s", static_cast<double>(p.pos_rw_m_per_sqrt_s));
    require(p.dvl_timeout_s > 0.0 && p.dvl_timeout_s <= 60.0, "dvl_timeout_s", "dvl_timeout_s",
            static_cast<double>(p.dvl_timeout_s));
    require(p.period_timeout_factor >= 1.0 && p.period_timeout_factor <= 20.0,
            "period_timeout_factor", "period_timeout_factor",
            static_cast<double>(p.period_timeout_factor));
    require(p.dropout_vel_std_mps > 0.0 && p.dropout_vel_std_mps < 10.0, "dropout_vel_std_mps",
            "dropout_vel_std_mps", static_cast<double>(p.dropout_vel_std_mps));
    require(p.surface_drift_std_mps > 0.0 && p.surface_drift_std_mps < 10.0,
            "surface_drift_std_mps", "surface_drift_std_mps",
            static_cast<double>(p.surface_drift_std_mps));
    require(p.helm_speed_rel_std >= 0.0 && p.helm_speed_rel_std <= 2.0, "helm_speed_rel_std",
            "helm_speed_rel_std", static_cast<double>(p.helm_speed_rel_std));
    require(p.current_rw_mps_per_sqrt_s >= 0.0 && p.current_rw_mps_per_sqrt_s < 1.0,
            "current_rw_mps_per_sqrt_s", "current_rw_mps_per_sqrt_s",
            static_cast<double>(p.current_rw_mps_per_sqrt_s));
    require(p.current_init_std_mps > 0.0 && p.current_init_std_mps <= 5.0, "current_init_std_mps",
            "current_init_std_mps", static_cast<double>(p.current_init_std_mps));
    require(p.current_change_std_mps >= 0.0 && p.current_change_std_mps <= 5.0,
            "current_change_std_mps", "current_change_std_mps",
            static_cast<double>(p.current_change_std_mps));
    require(p.max_speed_mps > 0.0 && p.max_speed_mps <= 50.0, "max_speed_mps", "max_speed_mps",
            static_cast<double>(p.max_speed_mps));
    require(p.max_dvl_gap_s > p.dvl_timeout_s && p.max_dvl_gap_s <= 3600.0, "max_dvl_gap_s",
            "max_dvl_gap_s", static_cast<double>(p.max_dvl_gap_s));
}

void validate_output_and_monitor(const NavParams &p) {
    require(p.nav_rate_hz > 0.0 && p.nav_rate_hz <= 1000.0, "nav_rate_hz", "nav_rate_hz",
            static_cast<double>(p.nav_rate_hz));
    require(p.trajectory_rate_hz > 0.0 && p.trajectory_rate_hz <= 1000.0, "trajectory_rate_hz",
            "trajectory_rate_hz", static_cast<double>(p.trajectory_rate_hz));
    require(p.window_republish_s >= 0.0 && p.window_republish_s <= 3600.0, "window_republish_s",
            "window_republish_s", static_cast<double>(p.window_republish_s));
    require(p.window_merge_s >= 0.0 && p.window_merge_s <= 3600.0, "window_merge_s",
            "window_merge_s", static_cast<double>(p.window_merge_s));
    require(p.aided_timeout_s >= 0.0, "aided_timeout_s", "aided_timeout_s",
            static_cast<double>(p.aided_timeout_s));
    require(p.window_capacity >= 16 && p.window_capacity <= (1 << 22), "window_capacity",
            "window_capacity", static_cast<double>(p.window_capacity));
    require(p.min_dive_s >= 0.0 && p.min_dive_s <= 86400.0, "min_dive_s", "min_dive_s",
            static_cast<double>(p.min_dive_s));
    require(p.nis_window >= 1 && p.nis_window <= 1000, "nis_window", "nis_window",
            static_cast<double>(p.nis_window));
    require(p.nis_confidence > 0.0 && p.nis_confidence < 1.0, "nis_confidence", "nis_confidence",
            static_cast<double>(p.nis_confidence));
    require(p.nis_prior_count >= 0.0 && p.nis_prior_count <= 1000.0, "nis_prior_count",
            "nis_prior_count", static_cast<double>(p.nis_prior_count));
    require(p.max_inflation >= 1.0 && p.max_inflation <= 1e4, "max_inflation", "max_inflation",
            static_cast<double>(p.max_inflation));
    require(p.reset_fixes >= 2 && p.reset_fixes <= 100, "reset_fixes", "reset_fixes",
            static_cast<double>(p.reset_fixes));
    require(p.init_fixes >= 1 && p.init_fixes <= 20, "init_fixes", "init_fixes",
            static_cast<double>(p.init_fixes));
}
} // namespace

void validate(const NavParams &p) {
    validate_sensors(p);
    validate_model(p);
    validate_output_and_monitor(p);
}

void PeriodMonitor::add(int64_t utime) {
    if (last_ > 0 && utime > last_) {
        dt_[next_] = dt_s(last_, utime);
        next_ = (next_ + 1) % kN;
        n_ = std::min(n_ + 1, kN);
        double v[kN];
        std::copy(dt_, dt_ + n_, v);
        std::nth_element(v, v + n_ / 2, v + n_);
        period_s_ = v[n_ / 2];
    }
    last_ = utime;
}

NavCore::NavCore(const NavParams &p, const GeoOrigin &origin)
    : p_(p), frame_(make_frame(origin)), win_((validate(p), p.window_capacity)),
      nis_({p.nis_window, p.nis_confidence, p.nis_prior_count, p.max_inflation}) {
    const size_t cap = static_cast<size_t>(p_.window_capacity);
    out_.resize(cap);
    xs_.resize(cap);
    Ps_.resize(cap);
    init_fixes_.reserve(static_cast<size_t>(p_.init_fixes) + 1);
    gated_fixes_.reserve(2 * static_cast<size_t>(p_.reset_fixes) + 1);
}

double NavCore::heading_var_now(int64_t utime) const {
    const double timeout =
        std::max(p_.heading_timeout_s, p_.period_timeout_factor * heading_period_.period_s());
    if (!have_heading_ || dt_s(heading_utime_, utime) > timeout)
        return p_.stale_heading_std_rad * p_.stale_heading_std_rad;
    return heading_var_;
}

double NavCore::dvl_timeout_s() const {
    return std::max(p_.dvl_timeout_s, p_.period_timeout_factor * dvl_period_.period_s());
}

double NavCore::heading_error(const StateVec &x, double psi_c) const {
    return x(kBias) + x(kDevCos) * std::cos(psi_c) + x(kDevSin) * std::sin(psi_c);
}

double NavCore::heading_error_var(const StateMat &P, double psi_c) const {
    Eigen::Vector3d h(1.0, std::cos(psi_c), std::sin(psi_c));
    return h.dot(P.block<3, 3>(kBias, kBias) * h);
}

bool NavCore::dived(int64_t utime) const {
    // a depth taken before the helm's latest surfacing says nothing about now
    const bool depth_fresh = depth_utime_ > 0 && utime >= depth_utime_ &&
                             depth_utime_ > surfaced_utime_ &&
                             dt_s(depth_utime_, utime) <= p_.depth_timeout_s;
    if (depth_fresh && depth_m_ > p_.gps_max_depth_m)
        return true;
    if (!have_mode_)
        return false;
    if (mode_ == VehicleMode::kOnTrack)
        return true;
    if (mode_ == VehicleMode::kIdle)
        return vehicle_depth_m_ > p_.gps_max_depth_m;
    return false;
}

void NavCore::push_step(int64_t utime, const StateMat &F, const StateVec &x_pred,
                        const StateMat &P_pred) {
    Step s;
    s.utime = utime;
    s.F = F;
    s.x_pred = x_pred;
    s.P_pred = P_pred;
    s.x_filt = x_;
    s.P_filt = P_;
    s.psi_meas = heading_rad_;
    s.psi_var = heading_var_now(utime);
    s.q_factor = nis_.factor();
    win_.push(s);
    counters_.window_merges = win_.merges();
}

NavCore::StepVelocity NavCore::step_velocity(bool dvl_valid, double psi) const {
    const double sp = std::sin(psi), cp = std::cos(psi);
    StepVelocity v;
    if (helm_model(dvl_valid)) {
        // Without bottom lock the vehicle moves at its through-water velocity
        // (the helm's speed along the heading now) plus the water current, a
        // state of the filter (kCurE, kCurN): fixed in the world, not in the body.
        v.ve = helm_speed_mps_ * sp + x_(kCurE);
        v.vn = helm_speed_mps_ * cp + x_(kCurN);
        return v;
    }
    // body velocity in the local frame: forward -> (sin, cos), starboard -> (cos, -sin)
    v.re = u_fwd_ * sp + u_stb_ * cp;
    v.rn = u_fwd_ * cp - u_stb_ * sp;
    v.ve = x_(kScale) * v.re;
    v.vn = x_(kScale) * v.rn;
    return v;
}

// The error of the helm model's through-water part: the vehicle follows the
// helm's speed only to helm_speed_rel_std (slip, acceleration), applied to the
// change d of the through-water velocity since the last dived ping; an error
// that persists (a speed the helm never reaches) is in the current state.
double NavCore::helm_var_rate(double psi) const {
    const double de = helm_speed_mps_ * std::sin(psi) - through_water_e_mps_;
    const double dn = helm_speed_mps_ * std::cos(psi) - through_water_n_mps_;
    return p_.helm_speed_rel_std * p_.helm_speed_rel_std * (de * de + dn * dn);
}

void NavCore::note_current(double psi) {
    through_water_e_mps_ = helm_speed_mps_ * std::sin(psi);
    through_water_n_mps_ = helm_speed_mps_ * std::cos(psi);
}

// Correlated velocity error since the start of the dropout (or surface drift):
// var = sd^2 T^2, added as sd^2 (T1^2 - T0^2) per step.
double NavCore::correlated_var(bool surface, double dt, double var_rate) {
    if (surface != surface_step_)
        dropout_s_ = 0.0;
    surface_step_ = surface;
    const double t1 = dropout_s_ + dt;
    const double var = var_rate * (t1 * t1 - dropout_s_ * dropout_s_);
    dropout_s_ = t1;
    return var;
}

bool NavCore::at_surface(int64_t utime) const {
    return !p_.dvl_at_surface && !dived(utime) &&
           ((have_mode_ && mode_ == VehicleMode::kSurfaced) ||
            (depth_utime_ > 0 && dt_s(depth_utime_, utime) <= p_.depth_timeout_s));
}

// The helm model (step_velocity): the position follows the current state, and
// the heading error rotates only the through-water part. At the surface the
// heading teaches the calibration nothing, as for the DVL there.
void NavCore::predict_helm(bool surface, double dt, double psi, double psi_var, StateMat *F,
                           Mat2 *Qp) {
    const double twe = helm_speed_mps_ * std::sin(psi), twn = helm_speed_mps_ * std::cos(psi);
    (*F)(kX, kCurE) = dt;
    (*F)(kY, kCurN) = dt;
    if (!surface) {
        const double h[3] = {1.0, std::cos(heading_rad_), std::sin(heading_rad_)};
        for (int i = 0; i < 3; i++) {
            (*F)(kX, kBias + i) = -twn * h[i] * dt;
            (*F)(kY, kBias + i) = twe * h[i] * dt;
        }
    }
    const Vec2 g(twn * dt, -twe * dt); // position sensitivity to heading noise
    *Qp += psi_var * g * g.transpose();
    *Qp += Mat2::Identity() * correlated_var(surface, dt, helm_var_rate(psi));
}

// The DVL's velocity (a valid ping, or the held one of a helm that never
// reports a speed): calibration couplings when dived; at the surface the ping
// moves the estimate with a correlated error since the last fix.
void NavCore::predict_dvl(bool surface, bool dvl_valid, double dvl_var, double dt, double psi_var,
                          const StepVelocity &v, StateMat *F, Mat2 *Qp) {
    if (surface) {
        const double sd = p_.surface_drift_std_mps;
        *Qp += Mat2::Identity() * correlated_var(true, dt, sd * sd);
        return;
    }
    // d(ve)/d(psi) = vn, d(vn)/d(psi) = -ve; d(psi)/d(b0, b1, b2) = -(1, cos, sin) psi_c
    const double h[3] = {1.0, std::cos(heading_rad_), std::sin(heading_rad_)};
    for (int i = 0; i < 3; i++) {
        (*F)(kX, kBias + i) = -v.vn * h[i] * dt;
        (*F)(kY, kBias + i) = v.ve * h[i] * dt;
    }
    (*F)(kX, kScale) = v.re * dt;
    (*F)(kY, kScale) = v.rn * dt;
    const Vec2 g(v.vn * dt, -v.ve * dt); // position sensitivity to heading error
    *Qp += psi_var * g * g.transpose();
    if (dvl_valid) {
        const double s = x_(kScale);
        *Qp += Mat2::Identity() * (s * s * dvl_var * dt * dt);
        surface_step_ = false;
        dropout_s_ = 0.0;
    } else {
        const double sd = p_.dropout_vel_std_mps;
        *Qp += Mat2::Identity() * correlated_var(false, dt, sd * sd);
    }
}

// The current state. A dived ping measures it (the DVL's ground velocity
// minus the helm's through-water velocity): the transition replaces it by
// that, with the ping's noise and its couplings to scale and heading error,
// so that an error of the helm's speed that persists is carried, not averaged
// away. Otherwise it is a random walk, widened by current_change_std_mps at
// every dive and surfacing (the drift at the surface is not the current at
// depth), and fixes estimate it through the helm model's position coupling.
void NavCore::predict_current(bool surface, bool dvl_valid, double dvl_var, double dt, double psi,
                              double psi_var, StateMat *F, StateVec *xp, StateMat *Q) {
    const double q = p_.current_rw_mps_per_sqrt_s * p_.current_rw_mps_per_sqrt_s * dt;
    (*Q)(kCurE, kCurE) = (*Q)(kCurN, kCurN) = q;
    if (surface != current_phase_surface_) {
        const double c = p_.current_change_std_mps;
        (*Q)(kCurE, kCurE) += c * c;
        (*Q)(kCurN, kCurN) += c * c;
        current_phase_surface_ = surface;
    }
    if (surface || !dvl_valid || !helm_speed_known_ || !held_ping_dived_)
        return;
    const double sp = std::sin(psi), cp = std::cos(psi), s = x_(kScale);
    const double re = u_fwd_ * sp + u_stb_ * cp, rn = u_fwd_ * cp - u_stb_ * sp;
    const double ze = s * re - helm_speed_mps_ * sp, zn = s * rn - helm_speed_mps_ * cp;
    (*xp)(kCurE) = ze;
    (*xp)(kCurN) = zn;
    (*F)(kCurE, kCurE) = (*F)(kCurN, kCurN) = 0.0;
    (*F)(kCurE, kScale) = re;
    (*F)(kCurN, kScale) = rn;
    const double h[3] = {1.0, std::cos(heading_rad_), std::sin(heading_rad_)};
    for (int i = 0; i < 3; i++) { // dz/dpsi = (zn, -ze), dpsi/db_i = -h_i
        (*F)(kCurE, kBias + i) = -zn * h[i];
        (*F)(kCurN, kBias + i) = ze * h[i];
    }
    const double r = s * s * dvl_var + psi_var * (ze * ze + zn * zn);
    (*Q)(kCurE, kCurE) = (*Q)(kCurN, kCurN) = r;
}

void NavCore::predict(int64_t utime, bool dvl_valid, double dvl_var) {
    const double dt = dt_s(t_us_, utime);
    if (dt <= 0.0)
        return;
    const double lambda = nis_.factor();
    window_factor_ = std::max(window_factor_, lambda);
    const bool surface = at_surface(utime);
    StateMat F = StateMat::Identity();
    StateVec xp = x_;
    Mat2 Qp = Mat2::Identity() * (p_.pos_rw_m_per_sqrt_s * p_.pos_rw_m_per_sqrt_s * dt);
    const double psi_var = heading_var_now(utime);
    const double psi = heading_rad_ - heading_error(x_, heading_rad_);
    const StepVelocity v = step_velocity(dvl_valid, psi);
    xp(kX) += v.ve * dt;
    xp(kY) += v.vn * dt;
    if (helm_model(dvl_valid))
        predict_helm(surface, dt, psi, psi_var, &F, &Qp);
    else
        predict_dvl(surface, dvl_valid, dvl_var, dt, psi_var, v, &F, &Qp);
    StateMat Q = StateMat::Zero();
    Q.block<2, 2>(kX, kX) = Qp;
    Q(kBias, kBias) = p_.bias_rw_rad_per_sqrt_s * p_.bias_rw_rad_per_sqrt_s * dt;
    Q(kDevCos, kDevCos) = Q(kDevSin, kDevSin) =
        p_.deviation_rw_rad_per_sqrt_s * p_.deviation_rw_rad_per_sqrt_s * dt;
    Q(kScale, kScale) = p_.scale_rw_per_sqrt_s * p_.scale_rw_per_sqrt_s * dt;
    predict_current(surface, dvl_valid, dvl_var, dt, psi, psi_var, &F, &xp, &Q);

    StateMat Pp = F * P_ * F.transpose() + lambda * Q;
    symmetrize(&Pp);
    x_ = xp;
    P_ = Pp;
    t_us_ = utime;
    vel_e_ = v.ve;
    vel_n_ = v.vn;
    push_step(utime, F, xp, Pp);
}

Input NavCore::add_heading(const HeadingSample &h) {
    Reject rej = Reject::kNone;
    if (!std::isfinite(h.heading_rad) || !std::isfinite(h.std_rad)) {
        rej = Reject::kNonFinite;
    } else if (std::fabs(h.heading_rad) > 4.0 * kPi || h.std_rad > 1.0 ||
               !utime_plausible(h.utime)) {
        rej = Reject::kAbsurdValue;
    } else if (have_heading_ && h.utime <= heading_utime_) {
        rej = Reject::kTimeBackwards;
    }
    if (rej != Reject::kNone) {
        ++counters_.heading_rejected;
        return Input::refused(reject_str(rej));
    }
    const double sd = std::max(h.std_rad > 0.0 ? h.std_rad : p_.heading_noise_std_rad,
                               p_.heading_noise_floor_rad);
    heading_rad_ = wrap_pi(h.heading_rad);
    heading_var_ = sd * sd;
    heading_utime_ = h.utime;
    have_heading_ = true;
    heading_period_.add(h.utime);
    counters_.heading_period_s = heading_period_.period_s();
    counters_.heading_rate_contradicts_config = heading_period_.period_s() > p_.heading_timeout_s;
    ++counters_.heading_accepted;
    return Input::ok();
}

Input NavCore::add_depth(const DepthSample &d) {
    Reject rej = Reject::kNone;
    if (!std::isfinite(d.depth_m) || !std::isfinite(d.std_m)) {
        rej = Reject::kNonFinite;
    } else if (!utime_plausible(d.utime) || d.depth_m < -100.0 || d.depth_m > 12000.0) {
        rej = Reject::kAbsurdValue;
    } else if (depth_utime_ > 0 && d.utime <= depth_utime_) {
        rej = Reject::kTimeBackwards;
    }
    if (rej != Reject::kNone) {
        ++counters_.depth_rejected;
        return Input::refused(reject_str(rej));
    }
    depth_utime_ = d.utime;
    depth_m_ = d.depth_m;
    ++counters_.depth_accepted;
    return Input::ok();
}

// The DVL checks. Not const: a lone ping after a long gap is remembered, so
// that the next one (the DVL resumed) is taken.
Reject NavCore::check_dvl(const DvlSample &d) {
    Reject rej = Reject::kNone;
    if (d.valid && (!std::isfinite(d.forward_mps) || !std::isfinite(d.starboard_mps) ||
                    !std::isfinite(d.fom_mps))) {
        rej = Reject::kNonFinite;
    } else if (!utime_plausible(d.utime) ||
               (d.valid && (std::hypot(d.forward_mps, d.starboard_mps) > p_.max_speed_mps ||
                            d.fom_mps > 1.0))) {
        rej = Reject::kAbsurdValue;
    } else if (have_dvl_ && d.utime <= last_dvl_utime_) {
        rej = Reject::kTimeBackwards;
    } else if (have_dvl_ && dt_s(last_dvl_utime_, d.utime) > p_.max_dvl_gap_s) {
        // a lone jump is refused; if the next ping follows this one, the DVL resumed
        if (gap_candidate_ && d.utime > gap_candidate_utime_ &&
            dt_s(gap_candidate_utime_, d.utime) <= dvl_timeout_s()) {
            gap_candidate_ = false;
        } else {
            gap_candidate_ = true;
            gap_candidate_utime_ = d.utime;
            rej = Reject::kTimeGap;
        }
    } else if (initialised_ && d.utime < t_us_) {
        rej = Reject::kTimeBackwards;
    }
    return rej;
}

Input NavCore::add_dvl(const DvlSample &d, NavSink *sink) {
    const Reject rej = check_dvl(d);
    if (rej != Reject::kNone) {
        ++counters_.dvl_rejected;
        return Input::refused(reject_str(rej));
    }
    gap_candidate_ = false;
    have_dvl_ = true;
    last_dvl_utime_ = d.utime;
    dvl_period_.add(d.utime);
    counters_.dvl_period_s = dvl_period_.period_s();
    counters_.dvl_rate_contradicts_config = dvl_period_.period_s() > p_.dvl_timeout_s;
    const double sd =
        std::max(d.fom_mps > 0.0 ? d.fom_mps : p_.dvl_noise_std_mps, p_.dvl_noise_floor_mps);
    if (!initialised_ || !have_heading_) {
        if (d.valid) {
            u_fwd_ = d.forward_mps;
            u_stb_ = d.starboard_mps;
            last_valid_dvl_utime_ = d.utime;
            dvl_var_ = sd * sd;
        }
        ++counters_.dvl_ignored; // taken: held for the first prediction
        return Input::ok();
    }
    const bool fresh = d.valid && dt_s(t_us_, d.utime) <= dvl_timeout_s();
    predict(d.utime, fresh, sd * sd);
    if (surface_step_)
        ++counters_.dvl_surface; // used for position only, with the surface error
    if (d.valid) {
        if (!fresh) {
            // the gap before this ping was predicted as a dropout; start from this ping
            ++counters_.dvl_dropouts;
        }
        u_fwd_ = d.forward_mps;
        u_stb_ = d.starboard_mps;
        dvl_var_ = sd * sd;
        last_valid_dvl_utime_ = d.utime;
        held_ping_dived_ = !surface_step_;
        if (held_ping_dived_)
            note_current(heading_rad_ - heading_error(x_, heading_rad_));
        ++counters_.dvl_accepted;
    } else {
        ++counters_.dvl_dropouts;
    }
    maybe_flush_window(sink);
    maybe_emit_nav(sink);
    return Input::ok();
}

Input NavCore::add_vehicle(const VehicleSample &v) {
    if (v.mode != VehicleMode::kSurfaced && v.mode != VehicleMode::kOnTrack &&
        v.mode != VehicleMode::kIdle) {
        ++counters_.vehicle_rejected;
        return Input::refused("unknown vehicle mode");
    }
    if (!utime_plausible(v.utime)) {
        ++counters_.vehicle_rejected;
        return Input::refused(reject_str(Reject::kAbsurdValue));
    }
    ++counters_.vehicle_msgs;
    if (v.mode == VehicleMode::kSurfaced &&
        (!have_mode_ || mode_ != VehicleMode::kSurfaced || v.event == VehicleEvent::kSurfaced))
        surfaced_utime_ = v.utime;
    mode_ = v.mode;
    have_mode_ = true;
    vehicle_depth_m_ = std::isfinite(v.depth_m) ? v.depth_m : 0.0;
    // a helm that never reports a speed (0) leaves the dropout model on the held velocity
    helm_speed_mps_ = std::isfinite(v.speed_mps) && v.speed_mps > 0.0 ? v.speed_mps : 0.0;
    helm_speed_known_ = helm_speed_known_ || helm_speed_mps_ > 0.0;
    return Input::ok();
}

Reject NavCore::check_gps(const GpsSample &g, double *zx, double *zy) const {
    if (!std::isfinite(g.lat_deg) || !std::isfinite(g.lon_deg) || !std::isfinite(g.h_std_m))
        return Reject::kNonFinite;
    if (g.fix_quality <= 0)
        return Reject::kNoFix;
    if (!utime_plausible(g.utime) || g.h_std_m > 1000.0 ||
        !frame_.to_local(g.lat_deg, g.lon_deg, zx, zy) || std::hypot(*zx, *zy) > 1e6)
        return Reject::kAbsurdValue;
    if (dived(g.utime))
        return Reject::kWhileDived;
    if (counters_.last_gps_utime != 0 && g.utime <= counters_.last_gps_utime)
        return Reject::kTimeBackwards;
    if (initialised_ && dt_s(g.utime, t_us_) > p_.gps_max_lag_s)
        return Reject::kTimeBackwards;
    return Reject::kNone;
}

Input NavCore::add_gps(const GpsSample &g, NavSink *sink) {
    GpsResult r;
    double zx = 0.0, zy = 0.0;
    r.reason = check_gps(g, &zx, &zy);
    if (r.reason != Reject::kNone) {
        ++counters_.gps_invalid;
        if (r.reason == Reject::kWhileDived) {
            ++counters_.gps_refused_dived;
            r.fix_x_m = zx;
            r.fix_y_m = zy;
            r.inflation = nis_.factor();
            if (sink != nullptr)
                sink->on_fix(g, r);
        }
        return Input::refused(reject_str(r.reason));
    }
    const double sd =
        std::max(g.h_std_m > 0.0 ? g.h_std_m : p_.gps_noise_std_m, p_.gps_noise_floor_m);
    counters_.last_gps_utime = g.utime;
    r.fix_x_m = zx;
    r.fix_y_m = zy;
    r.r_m2 = sd * sd;
    r = initialised_ ? update(g, zx, zy, sd * sd, sink) : init_on(g, zx, zy, sd * sd, sink);
    r.inflation = nis_.factor();
    if (sink != nullptr)
        sink->on_fix(g, r);
    maybe_flush_window(sink);
    maybe_emit_nav(sink);
    return Input::ok(); // taken: accepted, pending, gated or reset, as on_fix says
}

bool NavCore::agree(const PendingFix &a, const PendingFix &b) const {
    const double reach = std::sqrt(p_.gps_gate_chi2 * (a.var_m2 + b.var_m2)) +
                         p_.max_speed_mps * std::fabs(dt_s(a.utime, b.utime));
    return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) <= reach;
}

// Initialise only on init_fixes fixes that agree with each other: every pair
// within the innovation gate of their two variances plus what the vehicle can
// travel between them. The oldest is dropped until they do.
GpsResult NavCore::init_on(const GpsSample &g, double zx, double zy, double var, NavSink *) {
    GpsResult r;
    r.fix_x_m = zx;
    r.fix_y_m = zy;
    r.r_m2 = var;
    init_fixes_.push_back({g.utime, zx, zy, var});
    bool consistent = static_cast<int>(init_fixes_.size()) >= p_.init_fixes;
    for (size_t i = 0; consistent && i < init_fixes_.size(); ++i)
        for (size_t j = i + 1; consistent && j < init_fixes_.size(); ++j)
            consistent = agree(init_fixes_[i], init_fixes_[j]);
    if (!consistent) {
        while (!init_fixes_.empty() && (static_cast<int>(init_fixes_.size()) >= p_.init_fixes ||
                                        !agree(init_fixes_.front(), init_fixes_.back())))
            init_fixes_.erase(init_fixes_.begin());
        if (init_fixes_.empty())
            init_fixes_.push_back({g.utime, zx, zy, var});
        r.reason = Reject::kNotInitialised; // pending: a candidate, not a rejection
        r.outcome = FixOutcome::kPending;
        ++counters_.gps_init_pending;
        return r;
    }
    init_fixes_.clear();
    initialise(g.utime, zx, zy, var);
    const int64_t period = static_cast<int64_t>(std::llround(1e6 / p_.nav_rate_hz));
    next_nav_utime_ = (t_us_ / period) * period;
    r.accepted = true;
    r.initialised = true;
    r.outcome = FixOutcome::kAccepted;
    r.test_ratio = 0.0;
    ++counters_.gps_accepted;
    counters_.last_gps_test_ratio = 0.0;
    counters_.last_gps_accepted = true;
    return r;
}

void NavCore::initialise(int64_t utime, double zx, double zy, double var) {
    x_.setZero();
    x_(kX) = zx;
    x_(kY) = zy;
    x_(kScale) = 1.0;
    P_.setZero();
    P_(kX, kX) = P_(kY, kY) = var;
    P_(kBias, kBias) = p_.init_bias_std_rad * p_.init_bias_std_rad;
    P_(kDevCos, kDevCos) = P_(kDevSin, kDevSin) =
        p_.init_deviation_std_rad * p_.init_deviation_std_rad;
    P_(kScale, kScale) = p_.init_scale_std * p_.init_scale_std;
    P_(kCurE, kCurE) = P_(kCurN, kCurN) = p_.current_init_std_mps * p_.current_init_std_mps;
    t_us_ = utime;
    initialised_ = true;
    Step s;
    s.utime = utime;
    s.x_pred = s.x_filt = x_;
    s.P_pred = s.P_filt = P_;
    s.psi_meas = heading_rad_;
    s.psi_var = heading_var_now(utime);
    s.updated = true;
    s.q_factor = nis_.factor();
    win_.restart(s);
    last_fix_utime_ = utime;
    window_factor_ = nis_.factor();
}

GpsResult NavCore::update(const GpsSample &g, double zx, double zy, double var, NavSink *sink) {
    GpsResult r;
    r.fix_x_m = zx;
    r.fix_y_m = zy;
    r.r_m2 = var;
    if (g.utime > t_us_) {
        const bool dvl_fresh = dt_s(last_valid_dvl_utime_, g.utime) <= dvl_timeout_s();
        predict(g.utime, dvl_fresh, dvl_var_);
    }
    const Vec2 y(zx - x_(kX), zy - x_(kY));
    const Mat2 Pp = P_.block<2, 2>(kX, kX);
    const Mat2 S = Pp + Mat2::Identity() * var;
    const Eigen::LDLT<Mat2> S_ldlt(S);
    r.nis = y.dot(S_ldlt.solve(y));
    r.test_ratio = r.nis / p_.gps_gate_chi2;
    r.innov_e_m = y(0);
    r.innov_n_m = y(1);
    r.pred_cov[0] = Pp(0, 0);
    r.pred_cov[1] = Pp(0, 1);
    r.pred_cov[2] = Pp(1, 0);
    r.pred_cov[3] = Pp(1, 1);
    r.surfacing = dt_s(last_fix_utime_, g.utime) >= p_.min_dive_s;
    counters_.last_gps_test_ratio = r.test_ratio;
    if (!std::isfinite(r.test_ratio) || r.test_ratio > 1.0) {
        r.reason = Reject::kGate;
        r.outcome = FixOutcome::kGated;
        counters_.last_gps_accepted = false;
        ++counters_.gps_rejected;
        gated_fixes_.push_back({g.utime, zx, zy, var});
        if (static_cast<int>(gated_fixes_.size()) > 2 * p_.reset_fixes)
            gated_fixes_.erase(gated_fixes_.begin());
        if (locked_out())
            reset_to_gps(zx, zy, var, &r, sink);
        return r;
    }
    gated_fixes_.clear();
    if (r.surfacing) {
        nis_.add(r.nis, window_factor_);
        ++counters_.surfacings;
        counters_.surfacings_in_band += r.nis >= kChi2Dof2Lo && r.nis <= kChi2Dof2Hi;
        counters_.last_surfacing_nis = r.nis;
    }
    // Kalman update, Joseph form
    const int64_t prev_fix = win_.last_updated_index();
    const Mat2 R = Mat2::Identity() * var;
    const Gain PHt = P_.block<kStateDim, 2>(0, kX);
    const Gain K = S_ldlt.solve(PHt.transpose()).transpose();
    Eigen::Matrix<double, 2, kStateDim> H = Eigen::Matrix<double, 2, kStateDim>::Zero();
    H(0, kX) = 1.0;
    H(1, kY) = 1.0;
    const StateMat IKH = StateMat::Identity() - K * H;
    x_ += K * y;
    P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
    symmetrize(&P_);
    Step &cur = win_.edit_newest();
    cur.x_filt = x_;
    cur.P_filt = P_;
    cur.updated = true;
    if (surface_step_)
        dropout_s_ = 0.0; // the drift is known again up to this fix
    r.accepted = true;
    r.outcome = FixOutcome::kAccepted;
    counters_.last_gps_accepted = true;
    ++counters_.gps_accepted;

    // a fix soon after the previous one extends that window, re-published at
    // most every window_republish_s (a glider's 20-minute surfacing at 1 Hz
    // would otherwise smooth and refold its dive 1200 times)
    const bool opened = begin_window_if_due(prev_fix, g.utime);
    last_fix_utime_ = g.utime;
    window_factor_ = nis_.factor();
    pending_fix_ = r;
    emit_pending_ = true;
    if (opened || !window_published_ || dt_s(last_emit_utime_, g.utime) >= p_.window_republish_s)
        emit_window(r, sink);
    return r;
}

// Locked out: the newest gated fix and reset_fixes - 1 earlier ones of the run
// of gated fixes all agree with each other. Picked newest first, each agreeing
// with those picked before it, so that an outlier among them (a receiver's
// multipath jump, ~3 % of fixes) is passed over instead of restarting the count.
bool NavCore::locked_out() const {
    std::vector<const PendingFix *> picked;
    for (auto it = gated_fixes_.rbegin(); it != gated_fixes_.rend(); ++it) {
        bool ok = true;
        for (const PendingFix *q : picked)
            ok = ok && agree(*it, *q);
        if (ok)
            picked.push_back(&*it);
        if (static_cast<int>(picked.size()) == p_.reset_fixes)
            return true;
    }
    return false;
}

// Lock-out: reset_fixes gated fixes agree with each other and none with
// the filter. The window since the previous fix is published void (no samples,
// see emit_void_window), then the filter restarts on the fix.
void NavCore::reset_to_gps(double zx, double zy, double var, GpsResult *r, NavSink *sink) {
    const Vec2 jump(r->innov_e_m, r->innov_n_m);
    const int64_t prev_fix = win_.last_updated_index();
    const Step &first = win_.at(prev_fix); // the previous fix: where the travel began
    const Vec2 d_est(x_(kX) - first.x_filt(kX), x_(kY) - first.x_filt(kY));
    const Vec2 d_gps = d_est + jump;
    // where the jump is smaller than the travel (a rotation below 60 deg), it
    // says how far the heading error and the scale are off; a jump larger than
    // the travel (a receiver's jump at the surface) says nothing about them
    double dpsi = 0.0, dscale = 1.0;
    if (d_est.norm() > 10.0 && jump.norm() < d_est.norm()) {
        dpsi = wrap_pi(heading_of(d_gps) - heading_of(d_est));
        dscale = d_gps.norm() / d_est.norm();
    }
    // No DVL is off by half (uncalibrated ones: 3-25 %, docs/simulator.md): a
    // jump that needs more is a position fault, not a calibration error, and
    // calibrates nothing. A receiver's 300 m jump along a 340 m leg read as a
    // scale of 0.13; pinned at the clamp below with a variance of 0.76, the
    // filter was 30 % off at every later surfacing and reset ~600 times.
    if (std::fabs(dscale - 1.0) > kMaxDvlScaleError) {
        dpsi = 0.0;
        dscale = 1.0;
    }
    // Within that, a DVL is not off by more than a few prior sigmas: a travel
    // that the vehicle did not make (a leg flown on the helm model's speed with
    // a wrong current) must not shrink the scale towards 0, which would freeze
    // every later estimate; the rest of the jump stays in the variance.
    const double dscale_raw = dscale, lim = 3.0 * p_.init_scale_std;
    dscale = std::clamp(dscale, 1.0 - lim, 1.0 + lim);
    begin_window_if_due(prev_fix, t_us_);
    emit_void_window(*r, sink);
    window_published_ = true;
    emit_pending_ = false;
    force_new_window_ = true;

    const StateVec keep = x_;
    const StateMat keepP = P_;
    initialise(t_us_, zx, zy, var);
    x_(kBias) = keep(kBias) - dpsi; // true heading = estimated + dpsi
    x_(kDevCos) = keep(kDevCos);
    x_(kDevSin) = keep(kDevSin);
    x_(kScale) = keep(kScale) * dscale;
    x_(kCurE) = keep(kCurE); // the current is kept, as wide as it was or wider
    x_(kCurN) = keep(kCurN);
    P_(kCurE, kCurE) = std::max(P_(kCurE, kCurE), keepP(kCurE, kCurE));
    P_(kCurN, kCurN) = std::max(P_(kCurN, kCurN), keepP(kCurN, kCurN));
    P_(kBias, kBias) += dpsi * dpsi;
    P_(kDevCos, kDevCos) = std::max(P_(kDevCos, kDevCos), keepP(kDevCos, kDevCos));
    P_(kDevSin, kDevSin) = std::max(P_(kDevSin, kDevSin), keepP(kDevSin, kDevSin));
    P_(kScale, kScale) += (dscale_raw - 1.0) * (dscale_raw - 1.0);
    Step &first_now = win_.edit(0);
    first_now.x_pred = first_now.x_filt = x_;
    first_now.P_pred = first_now.P_filt = P_;
    first_now.q_factor = nis_.factor();
    gated_fixes_.clear();
    ++counters_.resets;
    r->outcome = FixOutcome::kReset;
}

// A fix soon after the previous one extends that window; otherwise (or after a
// reset) a new window starts at the previous fix's step. True: a new one.
bool NavCore::begin_window_if_due(int64_t prev_fix, int64_t utime) {
    if (force_new_window_ ||
        (window_published_ && dt_s(last_fix_utime_, utime) >= p_.window_merge_s)) {
        ++window_id_;
        win_.drop_before(prev_fix);
        force_new_window_ = false;
        return true;
    }
    return false;
}

// An accepted fix left unpublished is published once window_republish_s has
// passed since the latest publication: the window as it stood at that fix
// (the prediction-only steps after it change nothing before it).
void NavCore::maybe_flush_window(NavSink *sink) {
    if (emit_pending_ && dt_s(last_emit_utime_, t_us_) >= p_.window_republish_s)
        emit_window(pending_fix_, sink);
}

// The window up to its latest fix, smoothed. Its process noise was scaled by
// the inflation factor of each step's time; where the factor has grown since
// (this surfacing's NIS revealed a mismatch), the whole window is scaled by
// the ratio to the smallest factor it was built with, at every re-publication
// of it, so that the window that revealed the mismatch is folded with it.
void NavCore::emit_window(const GpsResult &r, NavSink *sink) {
    const int64_t n = win_.last_updated_index() + 1;
    win_.smooth(n, &xs_, &Ps_);
    double built_with = nis_.factor();
    for (int64_t k = 0; k < n; ++k)
        built_with = std::min(built_with, win_.at(k).q_factor);
    const double scale = std::max(1.0, nis_.factor() / built_with);
    const int64_t period = static_cast<int64_t>(std::llround(1e6 / p_.trajectory_rate_hz));
    const double mis_var = p_.misalignment_std_rad * p_.misalignment_std_rad;
    int m = 0;
    int64_t last_out = 0;
    for (int64_t k = 0; k < n; ++k) {
        const Step &s = win_.at(k);
        const bool keep = k == 0 || k == n - 1 || s.utime - last_out >= period - period / 10;
        if (!keep)
            continue;
        const size_t i = static_cast<size_t>(k);
        PoseSample &o = out_[static_cast<size_t>(m++)];
        o.utime = s.utime;
        o.x_m = xs_[i](kX);
        o.y_m = xs_[i](kY);
        o.heading_rad = wrap_pi(s.psi_meas - heading_error(xs_[i], s.psi_meas));
        o.pos_cov[0] = scale * Ps_[i](kX, kX);
        o.pos_cov[1] = scale * Ps_[i](kX, kY);
        o.pos_cov[2] = scale * Ps_[i](kY, kX);
        o.pos_cov[3] = scale * Ps_[i](kY, kY);
        o.heading_var_rad2 = s.psi_var + heading_error_var(Ps_[i], s.psi_meas) + mis_var;
        last_out = s.utime;
    }
    publish_window(r, m, sink);
    window_published_ = true;
    emit_pending_ = false;
    last_emit_utime_ = win_.at(n - 1).utime;
}

// The window that ends in a reset held poses that were wrong by up to the
// jump, growing along the window in a direction the filter cannot know. No
// covariance makes a Gaussian look an upper bound of the miss for an error
// that systematic: one as wide as the jump spreads the swath's coverage over
// ground the vehicle never saw (on a 30 deg compass step it overclaimed 0.018
// of mean E[W]; docs/navigation.md "Resets"). So the window is published void,
// without samples: covmap folds none of its looks and the planner sees the
// ground as unseen. Counted as the reset that caused it.
void NavCore::emit_void_window(const GpsResult &r, NavSink *sink) {
    publish_window(r, 0, sink);
}

// The window out_[0, n) closed by fix r (n = 0: void).
void NavCore::publish_window(const GpsResult &r, int n, NavSink *sink) {
    ++counters_.windows_published;
    if (sink == nullptr)
        return;
    Trajectory t;
    t.utime = win_.at(n > 0 ? win_.last_updated_index() : win_.size() - 1).utime;
    t.window_id = window_id_;
    t.window_start_utime = win_.at(0).utime;
    t.window_end_utime = t.utime;
    t.smoothed = n > 0;
    t.fix_x_m = r.fix_x_m;
    t.fix_y_m = r.fix_y_m;
    t.fix_test_ratio = r.test_ratio;
    t.samples = out_.data();
    t.n_samples = n;
    sink->on_trajectory(t);
}

NavEstimate NavCore::estimate() const {
    NavEstimate e;
    e.utime = t_us_;
    e.x = x_;
    e.P = P_;
    e.heading_rad = wrap_pi(heading_rad_ - heading_error(x_, heading_rad_));
    e.heading_var_rad2 = heading_var_now(t_us_) + heading_error_var(P_, heading_rad_) +
                         p_.misalignment_std_rad * p_.misalignment_std_rad;
    e.vel_east_mps = vel_e_;
    e.vel_north_mps = vel_n_;
    if (!initialised_) {
        e.status = NavStatus::kUninitialised;
    } else if (dt_s(last_valid_dvl_utime_, t_us_) > dvl_timeout_s()) {
        e.status = NavStatus::kDvlLost;
    } else if (dt_s(last_fix_utime_, t_us_) <= p_.aided_timeout_s) {
        e.status = NavStatus::kAided;
    } else {
        e.status = NavStatus::kDeadReckoning;
    }
    e.last_fix_utime = initialised_ ? last_fix_utime_ : 0;
    if (!window_published_) {
        e.window_id = window_id_;
    } else {
        const bool same = !force_new_window_ && dt_s(last_fix_utime_, t_us_) < p_.window_merge_s;
        e.window_id = same ? window_id_ : window_id_ + 1;
    }
    return e;
}

void NavCore::maybe_emit_nav(NavSink *sink) {
    if (sink == nullptr || !initialised_ || t_us_ < next_nav_utime_)
        return;
    sink->on_nav(estimate());
    const int64_t period = static_cast<int64_t>(std::llround(1e6 / p_.nav_rate_hz));
    next_nav_utime_ = (t_us_ / period + 1) * period;
}

} // namespace cov::nav
