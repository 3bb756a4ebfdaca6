// covsim - simulated AUV: publishes DVL, HEADING, GPS, DEPTH, VEHICLE, TRUTH and
// SONAR from the seeded simulator core in real time (or N x real time) and follows
// TRACK commands. SONAR is the payload's state: on while the vehicle is
// ON_TRACK, off otherwise, published on every change and at 1 Hz of simulated
// time; a change is ordered like covmission's (off before the VEHICLE message
// that leaves ON_TRACK, on after the one that enters it).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <lcm/lcm-cpp.hpp>
#include <limits>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <cov/sim_status_t.hpp>
#include <cov/sonar_t.hpp>

#include "cov/common/cli.hpp"
#include "cov/common/daemon.hpp"
#include "cov/common/toml_table.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "covsim/sim_config.hpp"

namespace {

struct Channels {
    std::string dvl = "DVL", heading = "HEADING", gps = "GPS", vehicle = "VEHICLE", truth = "TRUTH",
                track = "TRACK", status = "SIM_STATUS", sonar = "SONAR", depth = "DEPTH";
};

/** SONAR heartbeat period, simulated time, us (sonar_t: "at 1 Hz"). */
constexpr int64_t kSonarHeartbeatUs = 1000000;

struct Options {
    std::string config = COV_DEFAULT_CONFIG, url, seabed;
    double speedup = 1.0, duration_s = -1.0;
    long long seed = -1;
    bool auto_tracks = false, lockstep = false;
    double lockstep_timeout_s = 60.0;
    double settle_ms = 0.0;
    Channels ch;
};

cov::cli::Program program() {
    return {"covsim",
            COV_VERSION,
            "Usage: covsim [OPTION]...",
            "Simulated AUV (seeded, deterministic): follows TRACK commands and publishes DVL,\n"
            "HEADING, GPS (surfaced; the glider profile also in the first metres of a dive),\n"
            "DEPTH ([sim] depth_rate_hz), VEHICLE, TRUTH, SONAR (on while ON_TRACK; on change\n"
            "and at 1 Hz of simulated time) and SIM_STATUS. The sensor errors come from\n"
            "[sim] profile = default | low-cost-auv | glider (docs/simulator.md).",
            "Exit status: 0 on SIGINT/SIGTERM or after --duration, 1 on bad options or\n"
            "configuration, 2 on LCM failure.",
            1,
            0,
            true,
            true};
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    Channels &ch = o->ch;
    const double inf = std::numeric_limits<double>::infinity();
    return {
        {"config", 'c', "FILE",
         "config file ([origin], [sim]) (default " + std::string(COV_DEFAULT_CONFIG) + ")",
         cli::text(&o->config)},
        {"lcm-url", 'u', "URL", "LCM provider URL", cli::text(&o->url)},
        {"speedup", 's', "N", "simulated seconds per wall-clock second (default 1, max 1000)",
         cli::number(&o->speedup, 0.0, 1000.0, "s per s", true)},
        {"duration", 'd', "S", "stop after S simulated seconds (default: run until signalled)",
         cli::number(&o->duration_s, 0.0, inf, "s", true)},
        {"seed", 0, "N", "override [sim] seed",
         cli::integer(&o->seed, 0, std::numeric_limits<long long>::max())},
        {"seabed", 0, "CURVE",
         "SONAR seabed curve: cobble-10m | sand-10m | clay-10m or an\n"
         "id of [map.curves] (default [sim] seabed_curve)",
         cli::text(&o->seabed)},
        {"settle-ms", 0, "MS",
         "wall-clock pause before each VEHICLE mode change, so that\n"
         "NAV already due reaches covmap first (default 0: off;\n"
         "covmap orders SONAR/VEHICLE by utime, none is needed)",
         cli::number(&o->settle_ms, 0.0, 1000.0, "ms")},
        {"lockstep", 0, "",
         "deterministic live runs: simulated time stands still while\n"
         "the planner owes a decision (at start until the first\n"
         "TRACK, and after each track from the first GPS fix until\n"
         "the next TRACK), as covmission does in-process; steps of\n"
         "0.1 s of simulated time. The same seed then gives the\n"
         "same messages whatever the planner's or a restarted\n"
         "daemon's wall-clock delay; after TRACK -1 (done) time\n"
         "stops for good",
         cli::flag(&o->lockstep)},
        {"lockstep-timeout", 0, "S",
         "give up holding after S wall-clock seconds and run on to\n"
         "the next fix (default 60, max 3600; a refused fix gives no window)",
         cli::number(&o->lockstep_timeout_s, 0.0, 3600.0, "s", true)},
        {"auto-tracks", 0, "",
         "follow the built-in lawnmower over the [sim] box while no\n"
         "TRACK command has been received",
         cli::flag(&o->auto_tracks)},
        {"track-channel", 0, "NAME", "input  (default TRACK)", cli::text(&ch.track)},
        {"dvl-channel", 0, "NAME", "output (default DVL)", cli::text(&ch.dvl)},
        {"heading-channel", 0, "NAME", "output (default HEADING)", cli::text(&ch.heading)},
        {"gps-channel", 0, "NAME", "output (default GPS)", cli::text(&ch.gps)},
        {"vehicle-channel", 0, "NAME", "output (default VEHICLE)", cli::text(&ch.vehicle)},
        {"truth-channel", 0, "NAME", "output (default TRUTH)", cli::text(&ch.truth)},
        {"status-channel", 0, "NAME", "output (default SIM_STATUS)", cli::text(&ch.status)},
        {"sonar-channel", 0, "NAME", "output (default SONAR)", cli::text(&ch.sonar)},
        {"depth-channel", 0, "NAME", "output (default DEPTH)", cli::text(&ch.depth)},
    };
}

class Publisher : public cov::sim::SimSink {
  public:
    /** `sim` must outlive this publisher. SONAR's heartbeat follows the true
     *  (vehicle) clock, never a sensor's offset stamp. */
    Publisher(lcm::LCM *lcm, const Channels &ch, const cov::sim::Sim *sim, std::string curve,
              int64_t settle_us)
        : lcm_(lcm), ch_(ch), sim_(sim), curve_(std::move(curve)), settle_us_(settle_us) {}
    void on_heading(const cov::HeadingSample &s) override {
        sonar_heartbeat(sim_->utime());
        pub(ch_.heading, cov::to_lcm(s));
    }
    void on_dvl(const cov::DvlSample &s) override {
        sonar_heartbeat(sim_->utime());
        pub(ch_.dvl, cov::to_lcm(s));
    }
    void on_vehicle(const cov::VehicleSample &s) override {
        const bool on = s.mode == cov::VehicleMode::kOnTrack;
        if (s.event == cov::VehicleEvent::kTrackFinished)
            finished_count_++;
        if (s.mode != last_mode_)
            settle();
        last_mode_ = s.mode;
        if (!on && sonar_on_)
            publish_sonar(false, s.utime); // stop recording first
        sonar_heartbeat(sim_->utime());
        pub(ch_.vehicle, cov::to_lcm(s));
        if (on && !sonar_on_)
            publish_sonar(true, s.utime); // then start after the event
    }
    void on_gps(const cov::GpsSample &s, bool) override {
        gps_count_++;
        sonar_heartbeat(sim_->utime());
        pub(ch_.gps, cov::to_lcm(s));
    }
    void on_depth(const cov::DepthSample &s) override {
        sonar_heartbeat(sim_->utime());
        pub(ch_.depth, cov::to_lcm(s));
    }
    void on_truth(const cov::TruthSample &s) override {
        sonar_heartbeat(sim_->utime());
        pub(ch_.truth, cov::to_lcm(s));
    }
    /** Publish the current SONAR state (start-up, heartbeat, change). */
    void publish_sonar(bool on, int64_t utime) {
        sonar_on_ = on;
        last_sonar_us_ = utime;
        cov::sonar_t m;
        m.utime = utime;
        m.on = on;
        m.range_m = cov::sim::kSonarRangeM;
        m.curve = curve_;
        pub(ch_.sonar, m);
        sonar_published_++;
    }
    int64_t sonar_published() const { return sonar_published_; }
    int64_t gps_count() const { return gps_count_; }
    int64_t finished_count() const { return finished_count_; }

  private:
    /** Before a mode change: let covnav's NAV for the DVL already published
     *  reach the bus first, so that covmap sees NAV, VEHICLE and SONAR in the
     *  order lcm-logger records (a replay of the log then rebuilds covmap's map
     *  exactly). Twice per track; --settle-ms 0 turns it off. */
    void settle() const {
        if (settle_us_ > 0)
            std::this_thread::sleep_for(std::chrono::microseconds(settle_us_));
    }
    void sonar_heartbeat(int64_t utime) {
        if (last_sonar_us_ < 0 || utime - last_sonar_us_ >= kSonarHeartbeatUs)
            publish_sonar(sonar_on_, utime);
    }
    template <typename M> void pub(const std::string &c, const M &m) { lcm_->publish(c, &m); }
    lcm::LCM *lcm_;
    const Channels &ch_;
    const cov::sim::Sim *sim_;
    std::string curve_;
    int64_t settle_us_ = 0;
    cov::VehicleMode last_mode_ = cov::VehicleMode::kSurfaced;
    bool sonar_on_ = false;
    int64_t last_sonar_us_ = -1;
    int64_t sonar_published_ = 0;
    int64_t gps_count_ = 0, finished_count_ = 0;
};

struct TrackInbox {
    cov::sim::Sim *sim = nullptr;
    bool received = false;
    int64_t accepted = 0;   ///< TRACK commands taken (a new track or a cancel)
    bool cancelled = false; ///< a TRACK with track_id -1 came: the planner is done
    int64_t duplicates = 0;
    cov::RateLimitedLog log;
    void on_track(const lcm::ReceiveBuffer *rb, const std::string &ch) {
        cov::track_t m;
        if (!cov::decode_lcm(rb->data, rb->data_size, &m)) {
            log.log("%s: decode failed, dropped", ch.c_str());
            return;
        }
        if (m.track_id >= 0 && m.track_id == sim->track_id()) {
            duplicates++; // a re-send of the track already taken (the planner repeats
            return;       // TRACK until VEHICLE shows it started): never fly it twice
        }
        if (const cov::Input in = sim->command_track(cov::from_lcm(m)); !in) {
            log.log("%s: track %lld refused (%s)", ch.c_str(), static_cast<long long>(m.track_id),
                    in.reason);
            return;
        }
        received = true;
        accepted++;
        if (m.track_id < 0)
            cancelled = true;
    }
};

/** --lockstep: hold simulated time while the planner owes a decision. */
class Lockstep {
  public:
    Lockstep(const Publisher &pub, const TrackInbox &inbox, int64_t timeout_us)
        : pub_(pub), inbox_(inbox), timeout_us_(timeout_us) {}
    /** Called before each 0.1 s step; true: do not step now. */
    bool hold(int64_t now_us) {
        if (pub_.finished_count() != finished_seen_) { // a track ended: a decision is owed
            finished_seen_ = pub_.finished_count();
            accepted_at_await_ = inbox_.accepted;
            gps_at_await_ = pub_.gps_count();
            hold_since_us_ = -1;
        }
        if (inbox_.cancelled)
            return true; // the mission is over: the map stays as it is now
        if (inbox_.accepted != accepted_at_await_)
            return false; // decided
        // at start: hold at once; after a track: from the first fix (its window
        // is what the planner waits for)
        const bool at_point = finished_seen_ == 0 || pub_.gps_count() > gps_at_await_;
        if (!at_point || released_at_gps_ == pub_.gps_count())
            return false;
        if (hold_since_us_ < 0)
            hold_since_us_ = now_us;
        if (now_us - hold_since_us_ > timeout_us_) {
            released_at_gps_ = pub_.gps_count();
            hold_since_us_ = -1;
            timeouts_++;
            std::fprintf(stderr,
                         "covsim: --lockstep: no TRACK within %.0f s of wall-clock time: "
                         "running on to the next fix\n",
                         1e-6 * static_cast<double>(timeout_us_));
            return false;
        }
        return true;
    }
    int64_t timeouts() const { return timeouts_; }

  private:
    const Publisher &pub_;
    const TrackInbox &inbox_;
    int64_t timeout_us_;
    int64_t finished_seen_ = 0, accepted_at_await_ = 0, gps_at_await_ = 0;
    int64_t released_at_gps_ = -1, hold_since_us_ = -1, timeouts_ = 0;
};

// [sim] of the config file, then --seed and --seabed; throws on a bad value.
void load_config(const Options &o, cov::sim::SimParams *params, std::string *curve) {
    const toml::table root = cov::parse_toml_file(o.config);
    cov::sim::SimDaemonConfig dc = cov::sim::load_sim_daemon_config(root);
    *params = dc.params;
    *curve = dc.seabed_curve;
    if (o.seed >= 0)
        params->seed = static_cast<uint64_t>(o.seed);
    if (!o.seabed.empty()) {
        std::string why;
        if (!cov::sim::seabed_curve_known(root, o.seabed, &why))
            throw cov::ConfigError("--seabed: " + why);
        *curve = o.seabed;
    }
}

/** The periodic work: advance the simulation (real time x speedup, or lockstep), SIM_STATUS. */
class SimLoop {
  public:
    SimLoop(const Options &o, lcm::LCM *lcm, cov::sim::Sim *sim, Publisher *pub,
            const TrackInbox *inbox)
        : o_(o), lcm_(lcm), sim_(sim), pub_(pub), inbox_(inbox),
          lawnmower_(cov::sim::lawnmower_tracks(sim->params())),
          lock_(*pub, *inbox, static_cast<int64_t>(o.lockstep_timeout_s * 1e6)),
          wall0_(cov::monotonic_us()), sim0_(sim->utime()), last_now_us_(wall0_) {}

    /** 50 Hz of wall time: step the simulation to now. */
    void advance(int64_t now) {
        if (o_.lockstep)
            step_lockstep(now);
        else
            step_realtime(now);
        if (o_.duration_s > 0.0 && cov::dt_s(sim0_, sim_->utime()) >= o_.duration_s)
            cov::request_shutdown();
    }

    /** 1 Hz of wall time: SIM_STATUS. */
    void publish_status() {
        cov::sim_status_t s;
        const cov::sim::SimCounters &c = sim_->counters();
        s.utime = sim_->utime();
        s.speedup = o_.speedup;
        s.track_id = sim_->track_id();
        s.mode = static_cast<int8_t>(sim_->mode());
        s.dvl_published = c.dvl;
        s.heading_published = c.heading;
        s.gps_published = c.gps;
        s.gps_outliers = c.gps_outliers;
        s.tracks_received = c.tracks_received;
        s.tracks_rejected = c.tracks_rejected;
        lcm_->publish(o_.ch.status, &s);
    }

  private:
    static constexpr int64_t kLockStepUs = 100000; // as covmission: 0.1 s of simulated time

    void step_lockstep(int64_t now) {
        budget_us_ += static_cast<int64_t>(static_cast<double>(now - last_now_us_) * o_.speedup);
        last_now_us_ = now;
        budget_us_ = std::min<int64_t>(budget_us_, 20 * kLockStepUs);
        while (budget_us_ >= kLockStepUs) {
            if (lock_.hold(now)) {
                budget_us_ = 0;
                break;
            }
            sim_->step_to(sim_->utime() + kLockStepUs, *pub_);
            budget_us_ -= kLockStepUs;
        }
    }

    void step_realtime(int64_t now) {
        if (o_.auto_tracks && !inbox_->received && sim_->idle() && next_auto_ < lawnmower_.size())
            sim_->command_track(lawnmower_[next_auto_++]);
        const int64_t target =
            sim0_ + static_cast<int64_t>(static_cast<double>(now - wall0_) * o_.speedup);
        sim_->step_to(target, *pub_);
    }

    const Options &o_;
    lcm::LCM *lcm_;
    cov::sim::Sim *sim_;
    Publisher *pub_;
    const TrackInbox *inbox_;
    const std::vector<cov::TrackCommand> lawnmower_;
    size_t next_auto_ = 0;
    Lockstep lock_;
    int64_t wall0_, sim0_;
    int64_t budget_us_ = 0, last_now_us_;
};

} // namespace

int main(int argc, char **argv) {
    cov::RateLimitedLog::set_program("covsim");
    Options o;
    const cov::cli::Parsed args = cov::cli::parse(program(), option_table(&o), argc, argv);
    if (args.exit)
        return args.code;
    cov::sim::SimParams params;
    std::string curve;
    try {
        load_config(o, &params, &curve);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covsim: %s\n", e.what());
        return 1;
    }
    lcm::LCM lcm(o.url);
    if (!lcm.good()) {
        std::fprintf(stderr, "covsim: cannot create LCM with URL '%s'\n", o.url.c_str());
        return 2;
    }
    cov::sim::Sim sim(params);
    Publisher pub(&lcm, o.ch, &sim, curve, static_cast<int64_t>(o.settle_ms * 1000.0));
    TrackInbox inbox;
    inbox.sim = &sim;
    lcm::Subscription *sub = lcm.subscribe(o.ch.track, &TrackInbox::on_track, &inbox);
    sub->setQueueCapacity(cov::kLcmQueueCapacity);
    if (!cov::install_shutdown_handlers())
        return 2;
    pub.publish_sonar(false, sim.utime()); // the initial state: surfaced, off
    SimLoop loop(o, &lcm, &sim, &pub, &inbox);
    cov::PeriodicTask tasks[2];
    tasks[0].period_us = 20000; // advance the simulation at 50 Hz of wall time
    tasks[0].fn = [&](int64_t now) { loop.advance(now); };
    tasks[1].period_us = 1000000;
    tasks[1].fn = [&](int64_t) { loop.publish_status(); };
    const int rc = cov::run_lcm_loop(lcm.getUnderlyingLCM(), tasks, 2, 20);
    lcm.unsubscribe(sub);
    return rc == 0 ? 0 : 2;
}
