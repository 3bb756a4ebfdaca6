#include "sim_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cov::sim {

namespace {

uint64_t splitmix64(uint64_t *x) {
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}
uint64_t rotl(uint64_t x, int k) {
    return (x << k) | (x >> (64 - k));
}

// Stream ids: independent generators per noise source.
constexpr uint64_t kStreamDvl = 0x1001, kStreamCompass = 0x2002, kStreamGps = 0x3003,
                   kStreamEnv = 0x4004;
// The profile models' streams (never drawn from in the default profile, except
// the per-seed draws and DEPTH's noise, which change no other sample).
constexpr uint64_t kStreamSeedErrors = 0x5005, kStreamSurface = 0x6006, kStreamDvlLong = 0x7007,
                   kStreamDepth = 0x8008, kStreamJitter = 0x9009;

uint64_t stream_seed(uint64_t seed, uint64_t stream) {
    return seed * 0x100000001B3ULL + stream;
}

/** sign(u - 0.5) * (lo + (hi - lo) * v): a magnitude in [lo, hi] with a random sign. */
double signed_uniform(double u, double v, double lo, double hi) {
    return (u < 0.5 ? -1.0 : 1.0) * (lo + (hi - lo) * v);
}

int64_t period_steps(double rate_hz, int64_t step_us, const char *name) {
    const double period_us = 1e6 / rate_hz;
    const int64_t n = static_cast<int64_t>(std::llround(period_us / static_cast<double>(step_us)));
    if (n < 1 || std::fabs(static_cast<double>(n * step_us) - period_us) > 0.5) {
        throw ConfigError(std::string("sim: ") + name + " period (" + std::to_string(period_us) +
                          " us) is not a multiple of the integration step (" +
                          std::to_string(step_us) + " us)");
    }
    return n;
}

void require(bool ok, const char *field) {
    if (!ok)
        throw ConfigError(std::string("sim: invalid value of ") + field);
}

} // namespace

Rng::Rng(uint64_t seed) {
    uint64_t x = seed;
    for (auto &s : s_)
        s = splitmix64(&x);
}

uint64_t Rng::next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
}

double Rng::uniform() {
    return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

double Rng::normal() {
    if (have_spare_) {
        have_spare_ = false;
        return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0)
        u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    have_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
}

namespace {

/** lo <= hi, both in [0, max]. */
bool range_ok(double lo, double hi, double max) {
    return std::isfinite(lo) && std::isfinite(hi) && lo >= 0.0 && lo <= hi && hi <= max;
}

void validate_profile_models(const SimParams &p) {
    require(p.depth_noise_std_m >= 0.0 && p.depth_noise_std_m <= 10.0, "depth_noise_std_m");
    require(p.water_depth_m > 0.0 && std::isfinite(p.water_depth_m), "water_depth_m");
    require(range_ok(0.0, p.descent_rate_mps, 5.0), "descent_rate_mps");
    require(range_ok(0.0, p.ascent_rate_mps, 5.0), "ascent_rate_mps");
    require(p.surface_time_max_s == 0.0 || range_ok(p.surface_time_s, p.surface_time_max_s, 86400),
            "surface_time_max_s");
    require(range_ok(p.compass_bias_abs_min_rad, p.compass_bias_abs_max_rad, kPi / 2),
            "compass_bias_abs_min/max");
    require(range_ok(0.0, p.compass_deviation_max_rad, kPi / 4), "compass_deviation_max");
    require(range_ok(p.dvl_scale_err_min, p.dvl_scale_err_max, 0.4), "dvl_scale_err_min/max");
    require(range_ok(0.0, p.dvl_misalign_max_rad, kPi / 4), "dvl_misalign_max");
    require(p.dvl_period_max_s == 0.0 ||
                (p.dvl_period_min_s > 0.0 && range_ok(p.dvl_period_min_s, p.dvl_period_max_s, 60)),
            "dvl_period_min/max_s");
    require(range_ok(0.0, p.dvl_long_dropout_rate_per_s, 1.0) && p.dvl_long_dropout_min_s > 0.0 &&
                range_ok(p.dvl_long_dropout_min_s, p.dvl_long_dropout_max_s, 3600),
            "dvl_long_dropout");
    require(range_ok(0.0, p.dvl_surface_lock_prob, 1.0) &&
                range_ok(p.dvl_surface_rot_min_rad, p.dvl_surface_rot_max_rad, kPi),
            "dvl_surface");
    require(range_ok(p.gps_submerged_depth_min_m, p.gps_submerged_depth_max_m, 100),
            "gps_submerged_depth_min/max_m");
    require(range_ok(0.0, p.clock_offset_max_s, 10.0), "clock_offset_max_s");
    require(range_ok(0.0, p.clock_jitter_max_s, 1.0), "clock_jitter_max_s");
    require(std::isfinite(p.fault_gps_offset_m) && std::fabs(p.fault_gps_offset_m) <= 1e5 &&
                p.fault_gps_surfacing >= 1,
            "fault_gps_offset_m/surfacing");
    require(std::fabs(p.fault_compass_step_rad) <= kPi &&
                range_ok(0.0, p.fault_compass_step_at_s, 1e7),
            "fault_compass_step");
}

} // namespace

void validate(const SimParams &p) {
    auto fin = [](double v) { return std::isfinite(v); };
    require(p.step_hz >= 1.0 && p.step_hz <= 1000.0, "step_hz");
    require(fin(p.start_x_m) && fin(p.start_y_m) && fin(p.start_heading_rad), "start pose");
    require(p.speed_mps > 0.0 && p.speed_mps <= 5.0, "speed_mps");
    require(p.max_turn_rate_rad_s > 0.0 && p.max_turn_rate_rad_s <= 1.0, "max_turn_rate");
    require(p.heading_gain_per_s > 0.0 && p.heading_gain_per_s <= 10.0, "heading_gain_per_s");
    require(p.los_lookahead_m > 0.0 && fin(p.los_lookahead_m), "los_lookahead_m");
    require(p.los_max_correction_rad > 0.0 && p.los_max_correction_rad <= kPi / 2,
            "los_max_correction");
    require(p.capture_radius_m > 0.0 && fin(p.capture_radius_m), "capture_radius_m");
    require(p.surface_time_s >= 0.0 && fin(p.surface_time_s), "surface_time_s");
    require(fin(p.current_east_mps) && fin(p.current_north_mps) && fin(p.current_cross_track_mps),
            "current");
    require(p.current_var_std_mps >= 0.0 && p.current_tau_s > 0.0, "current variation");
    require(p.dvl_noise_std_mps >= 0.0 && p.dvl_scale > 0.5 && p.dvl_scale < 1.5,
            "dvl noise/scale");
    require(p.dvl_scale_random_std >= 0.0 && p.dvl_scale_random_std <= 0.3, "dvl_scale_random_std");
    require(p.dvl_dropout_rate_per_s >= 0.0 && p.dvl_dropout_mean_s > 0.0, "dvl dropout");
    require(p.compass_noise_std_rad >= 0.0 && fin(p.compass_bias_rad), "compass noise/bias");
    require(p.compass_bias_random_std_rad >= 0.0 && p.compass_bias_var_std_rad >= 0.0 &&
                p.compass_bias_tau_s > 0.0,
            "compass bias variation");
    require(p.gps_noise_std_m >= 0.0 && p.gps_outlier_prob >= 0.0 && p.gps_outlier_prob <= 1.0 &&
                p.gps_outlier_min_m >= 0.0 && p.gps_outlier_max_m >= p.gps_outlier_min_m,
            "gps");
    require(p.box_width_m > 0.0 && p.box_height_m > 0.0 && p.track_spacing_m > 0.0, "box");
    validate_profile_models(p);
}

std::vector<TrackCommand> lawnmower_tracks(const SimParams &p) {
    std::vector<TrackCommand> out;
    int64_t id = 0;
    for (double x = p.box_x_m; x <= p.box_x_m + p.box_width_m + 1e-9; x += p.track_spacing_m) {
        TrackCommand t;
        t.track_id = id;
        const bool north = (id % 2) == 0;
        t.start_x_m = x;
        t.end_x_m = x;
        t.start_y_m = north ? p.box_y_m : p.box_y_m + p.box_height_m;
        t.end_y_m = north ? p.box_y_m + p.box_height_m : p.box_y_m;
        t.speed_mps = p.speed_mps;
        t.reason = "lawnmower leg " + std::to_string(id);
        out.push_back(t);
        ++id;
    }
    return out;
}

Sim::Sim(const SimParams &p)
    : p_(p), frame_(p.origin), rng_dvl_(stream_seed(p.seed, kStreamDvl)),
      rng_compass_(stream_seed(p.seed, kStreamCompass)), rng_gps_(stream_seed(p.seed, kStreamGps)),
      rng_env_(stream_seed(p.seed, kStreamEnv)),
      rng_seed_errors_(stream_seed(p.seed, kStreamSeedErrors)),
      rng_surface_(stream_seed(p.seed, kStreamSurface)),
      rng_dvl_long_(stream_seed(p.seed, kStreamDvlLong)),
      rng_depth_(stream_seed(p.seed, kStreamDepth)),
      rng_jitter_{Rng(stream_seed(p.seed, kStreamJitter + kClockDvl)),
                  Rng(stream_seed(p.seed, kStreamJitter + kClockCompass)),
                  Rng(stream_seed(p.seed, kStreamJitter + kClockGps))} {
    validate(p_);
    step_us_ = static_cast<int64_t>(std::llround(1e6 / p_.step_hz));
    dvl_every_ = period_steps(p_.dvl_rate_hz, step_us_, "dvl_rate_hz");
    heading_every_ = period_steps(p_.heading_rate_hz, step_us_, "heading_rate_hz");
    gps_every_ = period_steps(p_.gps_rate_hz, step_us_, "gps_rate_hz");
    truth_every_ = period_steps(p_.truth_rate_hz, step_us_, "truth_rate_hz");
    heartbeat_every_ = period_steps(p_.vehicle_heartbeat_hz, step_us_, "vehicle_heartbeat_hz");
    depth_every_ = period_steps(p_.depth_rate_hz, step_us_, "depth_rate_hz");
    t_us_ = p_.start_utime;
    surfaced_at_us_ = t_us_;
    x_ = p_.start_x_m;
    y_ = p_.start_y_m;
    psi_ = wrap_pi(p_.start_heading_rad);
    dr_x_ = x_;
    dr_y_ = y_;
    bias_const_ = p_.compass_bias_rad + p_.compass_bias_random_std_rad * rng_env_.normal();
    dvl_scale_ = p_.dvl_scale + p_.dvl_scale_random_std * rng_env_.normal();
    bias_gm_ = p_.compass_bias_var_std_rad * rng_env_.normal(); // stationary start
    cur_gm_e_ = p_.current_var_std_mps * rng_env_.normal();
    cur_gm_n_ = p_.current_var_std_mps * rng_env_.normal();
    draw_per_seed_errors();
    last_compass_ = wrap_pi(compass_noise_free());
    track_.track_id = -1;
    begin_surface_interval(false);
}

void Sim::draw_per_seed_errors() {
    // Always the same draws in the same order, so that turning one model on
    // or off (an explicit key) leaves the others' values as they were.
    Rng &r = rng_seed_errors_;
    const double b0_sign = r.uniform(), b0_mag = r.uniform();
    const double dev_amp = r.uniform(), dev_phase = r.uniform();
    const double scale_sign = r.uniform(), scale_mag = r.uniform();
    const double misalign = r.uniform(), period = r.uniform();
    double clock[kClockCount];
    for (double &c : clock)
        c = r.uniform();

    if (p_.compass_bias_abs_max_rad > 0.0)
        bias_const_ += signed_uniform(b0_sign, b0_mag, p_.compass_bias_abs_min_rad,
                                      p_.compass_bias_abs_max_rad);
    if (p_.compass_deviation_max_rad > 0.0) {
        const double a = p_.compass_deviation_max_rad * dev_amp;
        err_.compass_b1_rad = a * std::cos(2.0 * kPi * dev_phase);
        err_.compass_b2_rad = a * std::sin(2.0 * kPi * dev_phase);
    }
    if (p_.dvl_scale_err_max > 0.0)
        dvl_scale_ +=
            signed_uniform(scale_sign, scale_mag, p_.dvl_scale_err_min, p_.dvl_scale_err_max);
    if (p_.dvl_misalign_max_rad > 0.0)
        err_.dvl_misalign_rad = p_.dvl_misalign_max_rad * (2.0 * misalign - 1.0);
    if (p_.dvl_period_max_s > 0.0) {
        const double period_s =
            p_.dvl_period_min_s + (p_.dvl_period_max_s - p_.dvl_period_min_s) * period;
        dvl_every_ =
            std::max<int64_t>(1, std::llround(period_s * kUsPerS / static_cast<double>(step_us_)));
    }
    if (p_.clock_offset_max_s > 0.0)
        for (int c = 0; c < kClockCount; ++c)
            err_.clock_offset_us[c] =
                std::llround(p_.clock_offset_max_s * (2.0 * clock[c] - 1.0) * kUsPerS);
    err_.compass_b0_rad = bias_const_;
    err_.dvl_scale = dvl_scale_;
    err_.dvl_period_us = dvl_every_ * step_us_;
}

void Sim::begin_surface_interval(bool draw_length) {
    surface_us_ = static_cast<int64_t>(p_.surface_time_s * kUsPerS);
    if (draw_length && p_.surface_time_max_s > 0.0) {
        const double u = rng_surface_.uniform();
        surface_us_ = static_cast<int64_t>(
            (p_.surface_time_s + (p_.surface_time_max_s - p_.surface_time_s) * u) * kUsPerS);
    }
    if (p_.dvl_surface_faults) {
        const double u_lock = rng_surface_.uniform(), u_sign = rng_surface_.uniform(),
                     u_mag = rng_surface_.uniform();
        surf_lock_ = u_lock < p_.dvl_surface_lock_prob;
        surf_rot_ =
            signed_uniform(u_sign, u_mag, p_.dvl_surface_rot_min_rad, p_.dvl_surface_rot_max_rad);
    }
}

Input Sim::command_track(const TrackCommand &t) {
    if (t.track_id < 0) {
        has_pending_ = false;
        return Input::ok();
    }
    const double len = std::hypot(t.end_x_m - t.start_x_m, t.end_y_m - t.start_y_m);
    const char *why = nullptr;
    if (!std::isfinite(t.start_x_m) || !std::isfinite(t.start_y_m) || !std::isfinite(t.end_x_m) ||
        !std::isfinite(t.end_y_m) || !std::isfinite(len) || !std::isfinite(t.speed_mps))
        why = "non-finite track";
    else if (len < 1.0 || len > 1e5)
        why = "track length outside [1 m, 100 km]";
    else if (t.speed_mps > 5.0)
        why = "track speed above 5 m/s";
    if (why != nullptr) {
        ++counters_.tracks_rejected;
        return Input::refused(why);
    }
    pending_ = t;
    has_pending_ = true;
    ++counters_.tracks_received;
    return Input::ok();
}

bool Sim::idle() const {
    return mode_ == VehicleMode::kSurfaced && !transit_ && !has_pending_ &&
           t_us_ - surfaced_at_us_ >= surface_us_;
}

void Sim::current(double *ce, double *cn) const {
    double e = p_.current_east_mps + cur_gm_e_;
    double n = p_.current_north_mps + cur_gm_n_;
    if (track_.track_id >= 0) {
        const double psi_t =
            std::atan2(track_.end_x_m - track_.start_x_m, track_.end_y_m - track_.start_y_m);
        e += p_.current_cross_track_mps * std::cos(psi_t);
        n += -p_.current_cross_track_mps * std::sin(psi_t);
    }
    *ce = e;
    *cn = n;
}

double Sim::desired_heading() const {
    if (transit_)
        return std::atan2(track_.start_x_m - dr_x_, track_.start_y_m - dr_y_);
    const double psi_t =
        std::atan2(track_.end_x_m - track_.start_x_m, track_.end_y_m - track_.start_y_m);
    const double e = (dr_x_ - track_.start_x_m) * std::cos(psi_t) -
                     (dr_y_ - track_.start_y_m) * std::sin(psi_t); // + starboard
    const double corr = std::clamp(-std::atan2(e, p_.los_lookahead_m), -p_.los_max_correction_rad,
                                   p_.los_max_correction_rad);
    return psi_t + corr;
}

double Sim::compass_noise_free() const {
    // Summed in this order so that without deviation the default profile's
    // numbers are bit-identical to what they always were.
    double h = psi_ + bias_const_ + bias_gm_;
    if (p_.compass_deviation_max_rad > 0.0)
        h += err_.compass_b1_rad * std::cos(psi_) + err_.compass_b2_rad * std::sin(psi_);
    if (p_.fault_compass_step_rad != 0.0)
        h += compass_fault_rad();
    return h;
}

double Sim::compass_fault_rad() const {
    const int64_t at_us = p_.start_utime + std::llround(p_.fault_compass_step_at_s * kUsPerS);
    return t_us_ >= at_us ? p_.fault_compass_step_rad : 0.0;
}

TruthSample Sim::truth() const {
    TruthSample s;
    s.utime = t_us_;
    s.x_m = x_;
    s.y_m = y_;
    s.heading_rad = psi_;
    double ce = 0.0, cn = 0.0;
    current(&ce, &cn);
    s.vel_east_mps = speed_cmd_ * std::sin(psi_) + ce;
    s.vel_north_mps = speed_cmd_ * std::cos(psi_) + cn;
    s.current_east_mps = ce;
    s.current_north_mps = cn;
    s.compass_bias_rad = bias_const_ + bias_gm_;
    if (p_.compass_deviation_max_rad > 0.0) // the total error at this heading
        s.compass_bias_rad +=
            err_.compass_b1_rad * std::cos(psi_) + err_.compass_b2_rad * std::sin(psi_);
    s.compass_bias_rad += compass_fault_rad();
    s.dvl_scale = dvl_scale_;
    s.track_id = track_.track_id;
    if (track_.track_id >= 0) {
        const double psi_t =
            std::atan2(track_.end_x_m - track_.start_x_m, track_.end_y_m - track_.start_y_m);
        s.cross_track_m =
            (x_ - track_.start_x_m) * std::cos(psi_t) - (y_ - track_.start_y_m) * std::sin(psi_t);
    }
    return s;
}

void Sim::step_to(int64_t utime, SimSink &sink) {
    while (t_us_ + step_us_ <= utime)
        step_once(sink);
}

int64_t Sim::stamp(SimClock c) {
    int64_t t = t_us_ + err_.clock_offset_us[c];
    if (p_.clock_jitter_max_s > 0.0)
        t += std::llround(p_.clock_jitter_max_s * (2.0 * rng_jitter_[c].uniform() - 1.0) * kUsPerS);
    return t;
}

void Sim::emit_vehicle(VehicleEvent ev, SimSink &sink) {
    VehicleSample v;
    v.utime = t_us_;
    v.event = ev;
    v.mode = mode_;
    v.track_id = track_.track_id;
    v.depth_m = depth_;
    v.speed_mps = speed_cmd_;
    sink.on_vehicle(v);
}

int Sim::helm(VehicleEvent *events) {
    int n_events = 0;
    const double track_speed = track_.speed_mps > 0.0 ? track_.speed_mps : p_.speed_mps;
    if (mode_ == VehicleMode::kSurfaced && !transit_) {
        speed_cmd_ = 0.0;
        if (has_pending_ && t_us_ - surfaced_at_us_ >= surface_us_) {
            track_ = pending_;
            track_done_ = false;
            has_pending_ = false;
            transit_ = std::hypot(track_.start_x_m - dr_x_, track_.start_y_m - dr_y_) >
                       p_.capture_radius_m;
        }
    }
    if (mode_ == VehicleMode::kSurfaced && !track_done_) {
        if (transit_) {
            speed_cmd_ = track_speed;
            if (std::hypot(track_.start_x_m - dr_x_, track_.start_y_m - dr_y_) <=
                p_.capture_radius_m)
                transit_ = false;
        }
        if (!transit_ && mode_ == VehicleMode::kSurfaced) {
            mode_ = VehicleMode::kOnTrack;
            speed_cmd_ = track_speed;
            dive_x_ = x_;
            dive_y_ = y_;
            dive_max_depth_m_ = 0.0;
            if (p_.gps_submerged_depth_max_m > 0.0)
                gps_cutoff_m_ = p_.gps_submerged_depth_min_m +
                                (p_.gps_submerged_depth_max_m - p_.gps_submerged_depth_min_m) *
                                    rng_surface_.uniform();
            events[n_events++] = VehicleEvent::kDived;
            events[n_events++] = VehicleEvent::kTrackStarted;
        }
    } else if (mode_ == VehicleMode::kOnTrack) {
        if (along_track_m() >= track_length_m()) {
            mode_ = VehicleMode::kSurfaced;
            surfaced_at_us_ = t_us_;
            begin_surface_interval(true);
            speed_cmd_ = 0.0;
            track_done_ = true;
            ++counters_.tracks_completed;
            events[n_events++] = VehicleEvent::kTrackFinished;
            events[n_events++] = VehicleEvent::kSurfaced;
        }
    }
    return n_events;
}

double Sim::track_length_m() const {
    return std::hypot(track_.end_x_m - track_.start_x_m, track_.end_y_m - track_.start_y_m);
}

double Sim::along_track_m() const {
    const double tx = track_.end_x_m - track_.start_x_m, ty = track_.end_y_m - track_.start_y_m;
    return ((dr_x_ - track_.start_x_m) * tx + (dr_y_ - track_.start_y_m) * ty) / track_length_m();
}

void Sim::update_depth(double dt) {
    if (mode_ != VehicleMode::kOnTrack) {
        depth_ = 0.0;
        return;
    }
    if (p_.descent_rate_mps <= 0.0) { // the default: at depth as soon as on track
        depth_ = p_.dive_depth_m;
        return;
    }
    double d = std::min(p_.dive_depth_m, depth_ + p_.descent_rate_mps * dt);
    if (p_.ascent_rate_mps > 0.0 && speed_cmd_ > 0.0) {
        // start climbing so as to reach the surface at the track's end (helm's estimate)
        const double left_s = std::max(0.0, track_length_m() - along_track_m()) / speed_cmd_;
        d = std::min(d, p_.ascent_rate_mps * left_s);
    }
    depth_ = std::max(0.0, d);
}

void Sim::step_once(SimSink &sink) {
    const double dt = static_cast<double>(step_us_) / kUsPerS;
    t_us_ += step_us_;
    ++n_step_;

    // --- environment: Gauss-Markov current and compass bias --------------------
    const double phi_c = std::exp(-dt / p_.current_tau_s);
    const double q_c = p_.current_var_std_mps * std::sqrt(1.0 - phi_c * phi_c);
    cur_gm_e_ = phi_c * cur_gm_e_ + q_c * rng_env_.normal();
    cur_gm_n_ = phi_c * cur_gm_n_ + q_c * rng_env_.normal();
    const double phi_b = std::exp(-dt / p_.compass_bias_tau_s);
    bias_gm_ = phi_b * bias_gm_ +
               p_.compass_bias_var_std_rad * std::sqrt(1.0 - phi_b * phi_b) * rng_env_.normal();

    // --- helm decisions (events are emitted after heading and DVL) -------------
    VehicleEvent events[2];
    const int n_events = helm(events);
    update_depth(dt);

    // --- dynamics: heading loop closed on the (biased) compass ------------------
    if (speed_cmd_ > 0.0) {
        const double err = wrap_pi(desired_heading() - compass_noise_free());
        const double rate = std::clamp(p_.heading_gain_per_s * err, -p_.max_turn_rate_rad_s,
                                       p_.max_turn_rate_rad_s);
        psi_ = wrap_pi(psi_ + rate * dt);
    }
    double ce = 0.0, cn = 0.0;
    current(&ce, &cn);
    const double ve = speed_cmd_ * std::sin(psi_) + ce;
    const double vn = speed_cmd_ * std::cos(psi_) + cn;
    x_ += ve * dt;
    y_ += vn * dt;

    // --- sensors ----------------------------------------------------------------
    if (n_step_ % heading_every_ == 0)
        emit_heading(sink);
    if (n_step_ % dvl_every_ == 0)
        emit_dvl(ve, vn, sink);
    for (int i = 0; i < n_events; ++i)
        emit_vehicle(events[i], sink);
    if (n_step_ % heartbeat_every_ == 0)
        emit_vehicle(VehicleEvent::kNone, sink);
    // (only on the way down: coming up, the receiver has no solution yet)
    dive_max_depth_m_ = std::max(dive_max_depth_m_, depth_);
    const bool fix_after_dive = mode_ == VehicleMode::kOnTrack && dive_max_depth_m_ < gps_cutoff_m_;
    if ((mode_ == VehicleMode::kSurfaced || fix_after_dive) && n_step_ % gps_every_ == 0)
        emit_gps(sink);
    if (n_step_ % depth_every_ == 0)
        emit_depth(sink);
    if (n_step_ % truth_every_ == 0)
        sink.on_truth(truth());
}

void Sim::emit_heading(SimSink &sink) {
    HeadingSample h;
    h.utime = stamp(kClockCompass);
    h.heading_rad =
        wrap_pi(compass_noise_free() + p_.compass_noise_std_rad * rng_compass_.normal());
    h.std_rad = p_.compass_noise_std_rad;
    last_compass_ = h.heading_rad;
    ++counters_.heading;
    sink.on_heading(h);
}

bool Sim::dvl_long_dropout() {
    if (p_.dvl_long_dropout_rate_per_s <= 0.0)
        return false;
    if (t_us_ < long_dropout_until_us_)
        return true;
    if (long_dropout_until_us_ >= 0 && !long_dropout_over_) {
        long_dropout_over_ = true; // the ping that ends one never starts the next
        return false;
    }
    const double period_s = static_cast<double>(dvl_every_ * step_us_) / kUsPerS;
    const double u = rng_dvl_long_.uniform(), v = rng_dvl_long_.uniform();
    if (u >= p_.dvl_long_dropout_rate_per_s * period_s)
        return false;
    const double dur_s =
        p_.dvl_long_dropout_min_s + (p_.dvl_long_dropout_max_s - p_.dvl_long_dropout_min_s) * v;
    long_dropout_until_us_ = t_us_ + std::llround(dur_s * kUsPerS);
    long_dropout_over_ = false;
    return true;
}

void Sim::emit_dvl(double ve, double vn, SimSink &sink) {
    DvlSample d;
    d.utime = stamp(kClockDvl);
    d.fom_mps = p_.dvl_noise_std_mps;
    d.altitude_m = p_.water_depth_m - depth_;
    const double period_s = static_cast<double>(dvl_every_ * step_us_) / kUsPerS;
    const double n1 = rng_dvl_.normal(), n2 = rng_dvl_.normal(), u = rng_dvl_.uniform();
    if (t_us_ >= dropout_until_us_ && u < p_.dvl_dropout_rate_per_s * period_s) {
        const double dur = -p_.dvl_dropout_mean_s * std::log(1.0 - rng_dvl_.uniform());
        dropout_until_us_ = t_us_ + static_cast<int64_t>(dur * kUsPerS);
    }
    const bool long_lost = dvl_long_dropout();
    const bool surface_fault = p_.dvl_surface_faults && mode_ == VehicleMode::kSurfaced;
    d.valid = t_us_ >= dropout_until_us_ && !long_lost && !(surface_fault && !surf_lock_);
    if (d.valid) {
        double fwd = ve * std::sin(psi_) + vn * std::cos(psi_);
        double stb = ve * std::cos(psi_) - vn * std::sin(psi_);
        if (err_.dvl_misalign_rad != 0.0 || surface_fault) {
            // the DVL measures in its own frame, yawed from the compass'
            const double a = psi_ + err_.dvl_misalign_rad + (surface_fault ? surf_rot_ : 0.0);
            fwd = ve * std::sin(a) + vn * std::cos(a);
            stb = ve * std::cos(a) - vn * std::sin(a);
            counters_.dvl_surface_fault_pings += surface_fault;
        }
        d.forward_mps = fwd / dvl_scale_ + p_.dvl_noise_std_mps * n1;
        d.starboard_mps = stb / dvl_scale_ + p_.dvl_noise_std_mps * n2;
        // helm dead reckoning: measured velocity rotated by its compass
        dr_last_ve_ =
            d.forward_mps * std::sin(last_compass_) + d.starboard_mps * std::cos(last_compass_);
        dr_last_vn_ =
            d.forward_mps * std::cos(last_compass_) - d.starboard_mps * std::sin(last_compass_);
    } else {
        ++counters_.dvl_dropout_pings;
    }
    if (dr_last_us_ >= 0) {
        dr_x_ += dr_last_ve_ * dt_s(dr_last_us_, t_us_);
        dr_y_ += dr_last_vn_ * dt_s(dr_last_us_, t_us_);
    }
    dr_last_us_ = t_us_;
    ++counters_.dvl;
    sink.on_dvl(d);
}

void Sim::emit_gps(SimSink &sink) {
    // after a dive the receiver repeats its last solution (the dive point)
    const bool submerged = mode_ == VehicleMode::kOnTrack;
    double gx = (submerged ? dive_x_ : x_) + p_.gps_noise_std_m * rng_gps_.normal();
    double gy = (submerged ? dive_y_ : y_) + p_.gps_noise_std_m * rng_gps_.normal();
    const bool outlier = rng_gps_.uniform() < p_.gps_outlier_prob;
    const double mag =
        p_.gps_outlier_min_m + (p_.gps_outlier_max_m - p_.gps_outlier_min_m) * rng_gps_.uniform();
    const double dir = 2.0 * kPi * rng_gps_.uniform();
    const bool fault = p_.fault_gps_offset_m != 0.0 && !submerged &&
                       counters_.tracks_completed == p_.fault_gps_surfacing;
    if (fault) { // the whole surfacing, consistently: not an outlier the gate sees alone
        gx += p_.fault_gps_offset_m;
        ++counters_.gps_fault_fixes;
    } else if (outlier) {
        gx += mag * std::sin(dir);
        gy += mag * std::cos(dir);
        ++counters_.gps_outliers;
    } else if (!submerged) {
        dr_x_ = gx; // the helm resets its dead reckoning on a good fix
        dr_y_ = gy;
    }
    counters_.gps_submerged += submerged;
    GpsSample g;
    g.utime = stamp(kClockGps);
    frame_.to_geodetic(gx, gy, &g.lat_deg, &g.lon_deg);
    g.alt_m = 0.0;
    g.h_std_m = p_.gps_noise_std_m;
    g.fix_quality = 1;
    g.num_sats = 9;
    ++counters_.gps;
    sink.on_gps(g, outlier || submerged || fault);
}

void Sim::emit_depth(SimSink &sink) {
    DepthSample d;
    d.utime = t_us_; // the pressure sensor is read by the vehicle computer: its clock
    d.depth_m = depth_ + p_.depth_noise_std_m * rng_depth_.normal();
    d.std_m = p_.depth_noise_std_m;
    ++counters_.depth;
    sink.on_depth(d);
}

} // namespace cov::sim
