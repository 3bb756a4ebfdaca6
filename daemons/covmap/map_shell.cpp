// map_shell.cpp - see map_shell.hpp.
#include "map_shell.hpp"

#include <cmath>

#include "cov/common/daemon.hpp"
#include "cov/coverage_resync_t.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "libcov/mapfile.h"

namespace cov {
namespace {
RateLimitedLog g_log;
}

MapShell::MapShell(lcm::LCM *lcm, std::unique_ptr<MapCore> core, MapChannels ch,
                   std::string checkpoint_path)
    : lcm_(lcm), core_(std::move(core)), ch_(std::move(ch)),
      checkpoint_path_(std::move(checkpoint_path)) {
    subs_.push_back(lcm_->subscribe(ch_.nav, &MapShell::on_nav, this));
    subs_.push_back(lcm_->subscribe(ch_.sonar, &MapShell::on_sonar, this));
    subs_.push_back(lcm_->subscribe(ch_.vehicle, &MapShell::on_vehicle, this));
    subs_.push_back(lcm_->subscribe(ch_.trajectory, &MapShell::on_trajectory, this));
    subs_.push_back(lcm_->subscribe(ch_.resync, &MapShell::on_resync, this));
    for (auto *s : subs_)
        s->setQueueCapacity(kLcmQueueCapacity);
}

MapShell::~MapShell() {
    for (auto *s : subs_)
        lcm_->unsubscribe(s);
}

void MapShell::bad_message(const std::string &ch, const char *type) {
    decode_failures_++;
    g_log.log("%s: message does not decode as %s (wrong type or corrupt): dropped", ch.c_str(),
              type);
}

void MapShell::refused(const std::string &ch, int64_t utime, const Input &verdict) {
    if (verdict)
        return;
    last_refusal_ = verdict.reason;
    g_log.log("%s utime %lld refused: %s", ch.c_str(), static_cast<long long>(utime),
              verdict.reason);
}

void MapShell::on_nav(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    nav_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m)) {
        core_->counters().nav_rejected++;
        return bad_message(ch, "cov.nav_t");
    }
    refused(ch, m.utime, core_->on_nav(m, &out_));
    flush();
}

void MapShell::on_sonar(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    sonar_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m)) {
        core_->counters().sonar_rejected++;
        return bad_message(ch, "cov.sonar_t");
    }
    refused(ch, m.utime, core_->on_sonar(m));
    flush();
}

void MapShell::on_vehicle(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    vehicle_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m)) {
        core_->counters().vehicle_rejected++;
        return bad_message(ch, "cov.vehicle_t");
    }
    refused(ch, m.utime, core_->on_vehicle(m));
    flush();
}

void MapShell::on_trajectory(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    nav_trajectory_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m)) {
        core_->counters().trajectory_rejected++;
        return bad_message(ch, "cov.nav_trajectory_t");
    }
    refused(ch, m.utime, core_->on_trajectory(m, &out_));
    flush();
}

void MapShell::on_resync(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    // a coverage_resync_t names the tiles a subscriber lacks (or asks for all)
    coverage_resync_t r;
    if (!decode_lcm(rb->data, rb->data_size, &r))
        return bad_message(ch, "cov.coverage_resync_t");
    core_->on_resync(r);
    publish_now();
}

void MapShell::publish_now() {
    core_->publish_now(&out_);
    flush();
}

void MapShell::flush() {
    MapCollector::Output out = out_.take();
    if (out.checkpoint_due && !checkpoint_path_.empty()) {
        cov_mapfile_meta_t meta{core_->last_utime(), core_->last_window_id(),
                                core_->config().origin_lat_deg, core_->config().origin_lon_deg};
        char err[512] = {0};
        cov_status_t st =
            cov_mapfile_save(checkpoint_path_.c_str(), core_->base(), &meta, err, sizeof err);
        if (st == COV_OK) {
            core_->counters().checkpoints_written++;
        } else {
            core_->counters().checkpoint_failures++;
            g_log.log("checkpoint failed (map kept in memory): %s", err);
        }
        if (out.has_status) { // report the checkpoint result in this status
            out.status.checkpoints_written = core_->counters().checkpoints_written;
            out.status.checkpoint_failures = core_->counters().checkpoint_failures;
            if (st != COV_OK)
                out.status.last_error = std::string("checkpoint: ") + err;
        }
    }
    for (const auto &t : out.tiles)
        lcm_->publish(ch_.tile, &t);
    if (out.has_status) {
        lcm_->publish(ch_.status, &out.status);
        last_status_ = out.status;
        last_refusal_.clear();
    }
}

void MapShell::heartbeat() {
    coverage_status_t s = last_status_;
    put_counters(core_->counters(), &s);
    if (!last_refusal_.empty())
        s.last_error = last_refusal_;
    lcm_->publish(ch_.heartbeat, &s);
}

} // namespace cov
