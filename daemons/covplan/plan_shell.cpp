// plan_shell.cpp - see plan_shell.hpp.
#include "plan_shell.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cov/common/daemon.hpp"
#include "cov/coverage_resync_t.hpp"
#include "cov/coverage_status_t.hpp"
#include "cov/coverage_tile_t.hpp"
#include "cov/nav_t.hpp"
#include "cov/nav_trajectory_t.hpp"
#include "cov/vehicle_t.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "libcov/tile_zstd.h"

namespace cov {
namespace {
RateLimitedLog g_log;
}

PlanShell::PlanShell(lcm::LCM *lcm, std::unique_ptr<PlanCore> core, PlanChannels ch,
                     PlanShellOptions opt)
    : lcm_(lcm), core_(std::move(core)), ch_(std::move(ch)), opt_(opt),
      seq_(opt.sequencer, core_->config()) {
    mission_ = to_lcm(seq_.waiting_report());
    track_ = track_t();
    mirror_.set_cold(cov_tile_codec_zstd(), static_cast<int64_t>(opt_.mirror_cold_after_s * 1e6),
                     opt_.mirror_cold_cache_tiles);
    subs_.push_back(lcm_->subscribe(ch_.tile, &PlanShell::on_tile, this));
    subs_.push_back(lcm_->subscribe(ch_.status, &PlanShell::on_status, this));
    subs_.push_back(lcm_->subscribe(ch_.nav, &PlanShell::on_nav, this));
    subs_.push_back(lcm_->subscribe(ch_.vehicle, &PlanShell::on_vehicle, this));
    subs_.push_back(lcm_->subscribe(ch_.trajectory, &PlanShell::on_trajectory, this));
    for (auto *s : subs_)
        s->setQueueCapacity(kLcmQueueCapacity);
}

PlanShell::~PlanShell() {
    for (auto *s : subs_)
        lcm_->unsubscribe(s);
}

void PlanShell::bad_message(const std::string &ch, const char *type) {
    counters_.decode_failures++;
    g_log.log("%s: message does not decode as %s (wrong type or corrupt): dropped", ch.c_str(),
              type);
}

void PlanShell::reject(const std::string &ch, const char *why) {
    counters_.rejected++;
    g_log.log("%s rejected: %s", ch.c_str(), why);
}

void PlanShell::refused(const std::string &ch, const Input &in) {
    if (!in)
        reject(ch, in.reason);
}

// ---- map -------------------------------------------------------------------

void PlanShell::request_resync(bool force) {
    if (resync_outstanding_ && !force)
        return; // tick() repeats it while unanswered
    coverage_resync_t r;
    const int64_t utime = std::max({status_utime_, nav_utime_, vehicle_utime_});
    if (!mirror_.repair_request(utime, &r, "covplan"))
        return; // nothing to ask
    lcm_->publish(ch_.resync, &r);
    counters_.resync_requests++;
    resync_outstanding_ = true;
    resync_sent_us_ = -1; // the next tick() stamps it
}

void PlanShell::on_tile(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    coverage_tile_t t;
    if (!decode_lcm(rb->data, rb->data_size, &t)) {
        bad_message(ch, "cov.coverage_tile_t");
        status_ok_ = false;
        request_resync(); // a tile may be lost in it
        return;
    }
    const bool was_out = mirror_.needs_resync();
    const TileMirror::Result r = mirror_.apply(t);
    counters_.tiles++;
    status_ok_ = false; // the map changed: wait for the status of this publication
    if (r == TileMirror::Result::kGap)
        counters_.tile_gaps++;
    if (r == TileMirror::Result::kInvalid)
        counters_.tiles_invalid++;
    if (r != TileMirror::Result::kApplied) {
        // with a tile table known, the next COVERAGE_STATUS names exactly the
        // tiles to ask for; before it, the request is a full one
        if (r == TileMirror::Result::kGap)
            g_log.log("%s: tiles lost before seq %lld: repair at the next status", ch.c_str(),
                      static_cast<long long>(t.seq));
        else
            g_log.log("%s: tile refused (%s): repair at the next status", ch.c_str(),
                      mirror_.last_error().c_str());
        if (!mirror_.table_known())
            request_resync();
    } else if (was_out && !mirror_.needs_resync() && resync_outstanding_) {
        counters_.resyncs_completed++; // the full batch we asked for
        resync_outstanding_ = false;
    }
}

void PlanShell::on_status(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    coverage_status_t s;
    if (!decode_lcm(rb->data, rb->data_size, &s))
        return bad_message(ch, "cov.coverage_status_t");
    counters_.statuses++;
    status_utime_ = std::max(status_utime_, s.utime);
    seq_.on_status(from_lcm(s));
    // the status's tile table says which tiles (and versions) make the map:
    // the mirror is exact, or knows exactly which tiles to ask for
    const bool agrees = mirror_.check_status(s);
    if (!agrees)
        counters_.status_mismatches++;
    status_ok_ = agrees && !mirror_.needs_resync() && mirror_.grid();
    if (status_ok_ && mirror_.cold())
        core_->refresh(mirror_.grid()); // the decision then reads few cold tiles
    if (!status_ok_) {
        if (!agrees)
            g_log.log("%s: the mirror lacks %lld tiles of publication %lld: asking for them",
                      ch.c_str(), static_cast<long long>(mirror_.missing_tiles()),
                      static_cast<long long>(s.publication));
        request_resync(true); // each status: ask for what is missing now
        return;
    }
    if (resync_outstanding_) {
        counters_.resyncs_completed++;
        resync_outstanding_ = false;
    }
    try_decide();
}

// ---- vehicle ---------------------------------------------------------------

void PlanShell::on_nav(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    nav_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m))
        return bad_message(ch, "cov.nav_t");
    if (!std::isfinite(m.x_m) || !std::isfinite(m.y_m))
        return reject(ch, "non-finite position");
    if (m.utime < nav_utime_)
        return reject(ch, "time went backwards");
    counters_.nav++;
    nav_utime_ = m.utime;
    if (m.status != nav_t::STATUS_UNINITIALISED) {
        nav_x_ = m.x_m;
        nav_y_ = m.y_m;
        have_nav_ = true;
    }
    if (have_nav_ || initial_wait_over_)
        seq_.on_start(nav_utime_); // the start decision is stamped with the latest NAV
    if (m.status != nav_t::STATUS_UNINITIALISED && seq_.awaiting_map())
        try_decide();
}

void PlanShell::on_vehicle(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    vehicle_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m))
        return bad_message(ch, "cov.vehicle_t");
    const bool was_after_track = seq_.after_track();
    const Input in = seq_.on_vehicle(from_lcm(m));
    if (!in)
        return refused(ch, in);
    counters_.vehicle++;
    vehicle_utime_ = m.utime;
    vehicle_track_ = m.track_id;
    if (seq_.after_track()) {
        mission_.state = mission_t::STATE_WAITING;
    } else if (was_after_track && !seq_.done()) {
        g_log.log("no smoothed window %.0f s after track %lld: deciding on the map as it is",
                  opt_.sequencer.no_window_timeout_us * 1e-6,
                  static_cast<long long>(seq_.track_id()));
        try_decide();
    }
}

void PlanShell::on_trajectory(const lcm::ReceiveBuffer *rb, const std::string &ch) {
    nav_trajectory_t m;
    if (!decode_lcm(rb->data, rb->data_size, &m))
        return bad_message(ch, "cov.nav_trajectory_t");
    const Input in = seq_.on_trajectory(from_lcm(m));
    if (!in)
        return refused(ch, in);
    counters_.trajectories++;
    try_decide(); // covmap may already have folded it
}

// ---- decisions -------------------------------------------------------------

void PlanShell::try_decide() {
    if (!status_ok_ || !mirror_.grid() || mirror_.needs_resync())
        return; // on_status() asks for the tiles
    const SeqStep step = seq_.next({true, 0});
    if (step.action == SeqAction::kDecide)
        decide(step);
}

void PlanShell::decide(const SeqStep &step) {
    const auto t0 = std::chrono::steady_clock::now();
    // as covmission: the drift model learns from the window of the track just flown
    if (step.observe_window)
        core_->observe_trajectory(seq_.window());
    PlanDecision d = core_->decide(mirror_.grid(), nav_x_, nav_y_);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    counters_.decisions++;
    const SeqDecision out = seq_.decided(d, step.utime);
    mission_ = to_lcm(out.mission);
    mission_.decision_ms = ms;
    lcm_->publish(ch_.mission, &mission_);
    track_t t = to_lcm(out.track);
    t.speed_mps = opt_.speed_mps;
    have_track_ = !d.done;
    if (have_track_)
        track_ = t;
    lcm_->publish(ch_.track, &t);
    if (opt_.log_decisions)
        std::fprintf(stderr,
                     "covplan: %s track %lld d=%.1f m mean=%.4f confident=%.4f (%.1f ms): %s\n",
                     d.done ? "done after" : "->",
                     static_cast<long long>(d.done ? seq_.tracks_commanded() : t.track_id),
                     d.offset_m, d.criteria.mean, d.confident_mean, ms, d.reason.c_str());
    decisions_.push_back(std::move(d));
}

void PlanShell::tick(int64_t now_us) {
    if (first_tick_us_ < 0)
        first_tick_us_ = now_us;
    if (seq_.start_pending() && !initial_wait_over_ &&
        now_us - first_tick_us_ >= opt_.initial_nav_wait_us) {
        initial_wait_over_ = true;
        seq_.on_start(nav_utime_);
        if (!have_nav_)
            g_log.log("no NAV position %.0f s after start: the first track assumes the vehicle "
                      "at (0, 0)",
                      opt_.initial_nav_wait_us * 1e-6);
        // no complete map yet (covmap publishes on input; a vehicle waiting for its
        // first track sends none): ask for one
        if (!status_ok_ || !mirror_.grid() || mirror_.needs_resync())
            request_resync();
        try_decide();
    }
    if (resync_outstanding_) {
        if (!mirror_.needs_resync()) {
            resync_outstanding_ = false;
        } else if (resync_sent_us_ < 0) {
            resync_sent_us_ = now_us;
        } else if (now_us - resync_sent_us_ >= opt_.resync_retry_us) {
            request_resync(true);
            resync_sent_us_ = now_us;
        }
    }
    if (last_heartbeat_us_ >= 0 && now_us - last_heartbeat_us_ < opt_.heartbeat_us)
        return;
    last_heartbeat_us_ = now_us;
    // re-send the current track until the vehicle shows it started (UDP may lose it)
    if (have_track_ && !seq_.done() && vehicle_track_ < track_.track_id) {
        lcm_->publish(ch_.track, &track_);
        counters_.track_resends++;
    }
    mission_t hb = mission_;
    hb.utime = std::max({mission_.utime, status_utime_, nav_utime_, vehicle_utime_});
    if (hb.utime <= 0)
        return; // no message time yet: a heartbeat would carry no time
    hb.state = seq_.done()      ? mission_t::STATE_DONE
               : seq_.waiting() ? mission_t::STATE_WAITING
                                : mission_t::STATE_TRACKING;
    lcm_->publish(ch_.mission, &hb);
    counters_.heartbeats++;
}

} // namespace cov
