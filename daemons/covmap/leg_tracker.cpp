// leg_tracker.cpp - see leg_tracker.hpp.
#include "leg_tracker.hpp"

#include "cov/common/samples.hpp"
#include "cov/vehicle_t.hpp"

#include <algorithm>
#include <cmath>

namespace cov {
namespace {
constexpr double kDeg = kPi / 180.0;
} // namespace

LegTracker::LegTracker(double straight_tol_deg, double max_turn_rate_deg_s,
                       std::string default_curve)
    : straight_tol_rad_(straight_tol_deg * kDeg), max_turn_rate_rad_s_(max_turn_rate_deg_s * kDeg),
      default_curve_(default_curve), curve_(std::move(default_curve)) {}

void LegTracker::on_sonar(int64_t utime, bool on, const std::string &curve) {
    SonarState st{utime, on, on ? curve : curve_};
    auto it = std::upper_bound(sonar_hist_.begin(), sonar_hist_.end(), utime,
                               [](int64_t t, const SonarState &x) { return t < x.utime; });
    sonar_hist_.insert(it, st);
    if (on)
        curve_ = curve;
}

void LegTracker::on_vehicle(int64_t utime, int8_t mode) {
    auto it = std::upper_bound(mode_hist_.begin(), mode_hist_.end(), utime,
                               [](int64_t t, const ModeState &x) { return t < x.utime; });
    mode_hist_.insert(it, ModeState{utime, mode});
}

const LegTracker::SonarState *LegTracker::sonar_at(int64_t utime) const {
    const SonarState *best = nullptr;
    for (const auto &s : sonar_hist_) {
        if (s.utime > utime)
            break;
        best = &s;
    }
    return best;
}

int8_t LegTracker::mode_at(int64_t utime) const {
    int8_t mode = -1;
    for (const auto &m : mode_hist_) {
        if (m.utime > utime)
            break;
        mode = m.mode;
    }
    return mode;
}

void LegTracker::prune_history(int64_t utime) {
    // keep the entry in force at utime and everything after it
    auto prune = [utime](auto &v) {
        size_t keep_from = 0;
        for (size_t i = 0; i < v.size(); i++)
            if (v[i].utime <= utime)
                keep_from = i;
        if (keep_from > 0)
            v.erase(v.begin(), v.begin() + static_cast<long>(keep_from));
    };
    prune(sonar_hist_);
    prune(mode_hist_);
}

void LegTracker::close_leg() {
    if (legs_.empty() || !legs_.back().open)
        return;
    legs_.back().open = false;
    if (legs_.back().samples.size() < 2)
        legs_.pop_back(); // a single pose looks at nothing
}

void LegTracker::start_leg(const cov_pose_sample_t &s, int64_t window_id,
                           const std::string &curve) {
    Leg leg;
    if (cov_pass_axis_from_heading(s.x_m, s.y_m, s.heading_rad, &leg.axis) != COV_OK)
        return; // no axis (a pose the core's checks let through cannot have one): no leg
    leg.window_id = window_id;
    leg.curve = curve;
    leg.samples.push_back(s);
    leg.axis_heading_rad = s.heading_rad;
    leg.a_done_m = 0.0;
    legs_.push_back(std::move(leg));
}

Leg *LegTracker::on_nav(const cov_pose_sample_t &s, int64_t window_id, int64_t last_folded) {
    const SonarState *sonar = sonar_at(s.utime);
    const bool surveying = sonar && sonar->on && mode_at(s.utime) == vehicle_t::MODE_ON_TRACK &&
                           window_id > last_folded;
    const std::string &curve = sonar ? sonar->curve : default_curve_;
    double turn_rate = 0;
    if (have_prev_nav_)
        turn_rate = std::fabs(wrap_pi(s.heading_rad - prev_nav_.heading_rad)) /
                    (static_cast<double>(s.utime - prev_nav_.utime) * 1e-6);
    Leg *extended = nullptr;
    if (surveying) {
        Leg *open = (!legs_.empty() && legs_.back().open) ? &legs_.back() : nullptr;
        if (open &&
            (open->window_id != window_id || open->curve != curve ||
             std::fabs(wrap_pi(s.heading_rad - open->axis_heading_rad)) > straight_tol_rad_)) {
            close_leg();
            open = nullptr;
        }
        if (open) {
            open->samples.push_back(s);
            extended = open;
        } else if (!have_prev_nav_ || turn_rate <= max_turn_rate_rad_s_) {
            start_leg(s, window_id, curve);
        }
    } else {
        close_leg();
    }
    prev_nav_ = s;
    have_prev_nav_ = true;
    prune_history(s.utime);
    return extended;
}

std::vector<Leg> LegTracker::take_through(int64_t window_id) {
    if (!legs_.empty() && legs_.back().open && legs_.back().window_id <= window_id)
        close_leg();
    std::vector<Leg> fold, keep;
    for (Leg &leg : legs_)
        (leg.window_id > window_id ? keep : fold).push_back(std::move(leg));
    legs_ = std::move(keep);
    return fold;
}

} // namespace cov
