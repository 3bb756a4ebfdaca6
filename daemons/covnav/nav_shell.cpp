#include "covnav/nav_shell.hpp"

#include <cmath>

#include "cov/common/daemon.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "cov/wire/nav_convert.hpp"

namespace cov::nav {

NavShell::NavShell(lcm::LCM *lcm, const NavParams &p, const GeoOrigin &origin,
                   const NavChannels &ch)
    : lcm_(lcm), core_(p, origin), ch_(ch) {
    subs_[0] = lcm_->subscribe(ch_.dvl, &NavShell::on_dvl, this);
    subs_[1] = lcm_->subscribe(ch_.heading, &NavShell::on_heading, this);
    subs_[2] = lcm_->subscribe(ch_.gps, &NavShell::on_gps, this);
    subs_[3] = lcm_->subscribe(ch_.vehicle, &NavShell::on_vehicle, this);
    subs_[4] = lcm_->subscribe(ch_.depth, &NavShell::on_depth, this);
    for (auto *s : subs_)
        if (s != nullptr)
            s->setQueueCapacity(kLcmQueueCapacity);
}

NavShell::~NavShell() {
    for (auto *s : subs_)
        if (s != nullptr)
            lcm_->unsubscribe(s);
}

void NavShell::on_nav(const NavEstimate &e) {
    const cov::nav_t m = to_nav_msg(e);
    lcm_->publish(ch_.nav, &m);
}

void NavShell::on_fix(const GpsSample &g, const GpsResult &r) {
    if (r.outcome == FixOutcome::kGated || r.outcome == FixOutcome::kReset)
        log_.log("GPS: %s (test ratio %.2f), utime %lld", fix_outcome_str(r.outcome), r.test_ratio,
                 (long long)g.utime);
}

void NavShell::on_trajectory(const Trajectory &t) {
    const cov::nav_trajectory_t m = to_trajectory_msg(t);
    lcm_->publish(ch_.trajectory, &m);
}

void NavShell::on_dvl(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    cov::dvl_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m)) {
        ++decode_errors_;
        log_.log("%s: decode failed, dropped", ch.c_str());
        return;
    }
    const Input r = core_.add_dvl(from_lcm(m), this);
    if (!r)
        log_.log("%s: rejected (%s), utime %lld", ch.c_str(), r.reason, (long long)m.utime);
}

void NavShell::on_heading(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    cov::heading_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m)) {
        ++decode_errors_;
        log_.log("%s: decode failed, dropped", ch.c_str());
        return;
    }
    const Input r = core_.add_heading(from_lcm(m));
    if (!r)
        log_.log("%s: rejected (%s), utime %lld", ch.c_str(), r.reason, (long long)m.utime);
}

void NavShell::on_gps(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    cov::gps_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m)) {
        ++decode_errors_;
        log_.log("%s: decode failed, dropped", ch.c_str());
        return;
    }
    const Input r = core_.add_gps(from_lcm(m), this);
    if (!r)
        log_.log("%s: rejected (%s), utime %lld", ch.c_str(), r.reason, (long long)m.utime);
}

void NavShell::on_vehicle(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    cov::vehicle_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m)) {
        ++decode_errors_;
        log_.log("%s: decode failed, dropped", ch.c_str());
        return;
    }
    const Input r = core_.add_vehicle(from_lcm(m));
    if (!r)
        log_.log("%s: rejected (%s), utime %lld", ch.c_str(), r.reason, (long long)m.utime);
}

void NavShell::on_depth(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    cov::depth_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m)) {
        ++decode_errors_;
        log_.log("%s: decode failed, dropped", ch.c_str());
        return;
    }
    const Input r = core_.add_depth(from_lcm(m));
    if (!r)
        log_.log("%s: rejected (%s), utime %lld", ch.c_str(), r.reason, (long long)m.utime);
}

void NavShell::publish_status() {
    const NavCounters &c = core_.counters();
    const NavEstimate e = core_.estimate();
    cov::nav_status_t s;
    s.utime = core_.utime();
    s.dvl_accepted = c.dvl_accepted;
    s.dvl_rejected = c.dvl_rejected;
    s.dvl_dropouts = c.dvl_dropouts;
    s.dvl_ignored = c.dvl_ignored;
    s.heading_accepted = c.heading_accepted;
    s.heading_rejected = c.heading_rejected;
    s.gps_accepted = c.gps_accepted;
    s.gps_rejected = c.gps_rejected;
    s.gps_invalid = c.gps_invalid;
    s.gps_refused_dived = c.gps_refused_dived;
    s.gps_resets = c.resets;
    s.depth_accepted = c.depth_accepted;
    s.depth_rejected = c.depth_rejected;
    s.dvl_surface = c.dvl_surface;
    s.vehicle_msgs = c.vehicle_msgs;
    s.decode_errors = decode_errors_;
    s.last_gps_test_ratio = c.last_gps_test_ratio;
    s.last_gps_accepted = c.last_gps_accepted;
    s.last_gps_utime = c.last_gps_utime;
    s.windows_published = c.windows_published;
    s.window_merges = c.window_merges;
    s.inflation = core_.inflation();
    s.recent_nis = core_.recent_nis();
    s.last_surfacing_nis = c.last_surfacing_nis;
    s.surfacings = c.surfacings;
    s.surfacings_in_band = c.surfacings_in_band;
    s.dvl_period_s = c.dvl_period_s;
    s.heading_period_s = c.heading_period_s;
    s.dvl_rate_warning = c.dvl_rate_contradicts_config;
    s.heading_rate_warning = c.heading_rate_contradicts_config;
    s.deviation_cos_rad = e.x(kDevCos);
    s.deviation_sin_rad = e.x(kDevSin);
    s.deviation_std_rad = std::sqrt(e.P(kDevCos, kDevCos) + e.P(kDevSin, kDevSin));
    s.compass_bias_rad = e.x(kBias);
    s.compass_bias_std_rad = std::sqrt(e.P(kBias, kBias));
    s.dvl_scale = e.x(kScale);
    s.dvl_scale_std = std::sqrt(e.P(kScale, kScale));
    s.pos_std_m = std::sqrt(e.P(kX, kX) + e.P(kY, kY));
    s.status = static_cast<int8_t>(e.status);
    lcm_->publish(ch_.status, &s);
}

} // namespace cov::nav
