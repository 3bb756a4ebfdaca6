// covsim - simulated AUV: publishes DVL, HEADING, GPS, DEPTH, VEHICLE, TRUTH and
// SONAR from the seeded simulator core in real time (or N x real time) and follows
// TRACK commands. SONAR is the payload's state: on while the vehicle is
// ON_TRACK, off otherwise, published on every change and at 1 Hz of simulated
// time; a change is ordered like covmission's (off before the VEHICLE message
// that leaves ON_TRACK, on after the one that enters it).
#include <getopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <cov/sim_status_t.hpp>
#include <cov/sonar_t.hpp>

#include "cov/common/daemon.hpp"
#include "cov/common/lcm_convert.hpp"
#include "cov/common/toml_table.hpp"
#include "covsim/sim_config.hpp"

namespace {

struct Channels {
    std::string dvl = "DVL", heading = "HEADING", gps = "GPS", vehicle = "VEHICLE", truth = "TRUTH",
                track = "TRACK", status = "SIM_STATUS", sonar = "SONAR", depth = "DEPTH";
};

void usage(FILE *f) {
    std::fprintf(
        f,
        "Usage: covsim [OPTION]...\n"
        "Simulated AUV (seeded, deterministic): follows TRACK commands and publishes DVL,\n"
        "HEADING, GPS (surfaced; the glider profile also in the first metres of a dive),\n"
        "DEPTH ([sim] depth_rate_hz), VEHICLE, TRUTH, SONAR (on while ON_TRACK; on change\n"
        "and at 1 Hz of simulated time) and SIM_STATUS. The sensor errors come from\n"
        "[sim] profile = default | low-cost-auv | glider (docs/simulator.md).\n"
        "\n"
        "  -c, --config=FILE          config file ([origin], [sim]) (default %s)\n"
        "  -u, --lcm-url=URL          LCM provider URL\n"
        "  -s, --speedup=N            simulated seconds per wall-clock second (default 1, max "
        "1000)\n"
        "  -d, --duration=S           stop after S simulated seconds (default: run until "
        "signalled)\n"
        "      --seed=N               override [sim] seed\n"
        "      --seabed=CURVE         SONAR seabed curve: cobble-10m | sand-10m | clay-10m or an\n"
        "                             id of [map.curves] (default [sim] seabed_curve)\n"
        "      --settle-ms=MS         wall-clock pause before each VEHICLE mode change, so that\n"
        "                             NAV already due reaches covmap first (default 0: off;\n"
        "                             covmap orders SONAR/VEHICLE by utime, none is needed)\n"
        "      --lockstep             deterministic live runs: simulated time stands still while\n"
        "                             the planner owes a decision (at start until the first\n"
        "                             TRACK, and after each track from the first GPS fix until\n"
        "                             the next TRACK), as covmission does in-process; steps of\n"
        "                             0.1 s of simulated time. The same seed then gives the\n"
        "                             same messages whatever the planner's or a restarted\n"
        "                             daemon's wall-clock delay; after TRACK -1 (done) time\n"
        "                             stops for good\n"
        "      --lockstep-timeout=S   give up holding after S wall-clock seconds and run on to\n"
        "                             the next fix (default 60; a refused fix gives no window)\n"
        "      --auto-tracks          follow the built-in lawnmower over the [sim] box while no\n"
        "                             TRACK command has been received\n"
        "      --dvl-channel=NAME     (default DVL)      --heading-channel=NAME (default HEADING)\n"
        "      --gps-channel=NAME     (default GPS)      --vehicle-channel=NAME (default VEHICLE)\n"
        "      --truth-channel=NAME   (default TRUTH)    --track-channel=NAME   (default TRACK)\n"
        "      --status-channel=NAME  (default SIM_STATUS) --sonar-channel=NAME   (default SONAR)\n"
        "      --depth-channel=NAME   (default DEPTH)\n"
        "  -h, --help                 this help\n"
        "  -V, --version              version\n",
        COV_DEFAULT_CONFIG);
}

/** SONAR heartbeat period, simulated time, us (sonar_t: "at 1 Hz"). */
constexpr int64_t kSonarHeartbeatUs = 1000000;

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

} // namespace

int main(int argc, char **argv) {
    cov::RateLimitedLog::set_program("covsim");
    std::string config = COV_DEFAULT_CONFIG, url;
    double speedup = 1.0, duration_s = -1.0;
    long long seed = -1;
    bool auto_tracks = false, lockstep = false;
    double lockstep_timeout_s = 60.0;
    Channels ch;
    std::string seabed;
    double settle_ms = 0.0;
    enum {
        kSeed = 1000,
        kAuto,
        kDvl,
        kHeading,
        kGps,
        kVehicle,
        kTruth,
        kTrack,
        kStatus,
        kSeabed,
        kSonar,
        kSettle,
        kLockstep,
        kLockTimeout,
        kDepth
    };
    static const struct option opts[] = {
        {"config", required_argument, nullptr, 'c'},
        {"lcm-url", required_argument, nullptr, 'u'},
        {"speedup", required_argument, nullptr, 's'},
        {"duration", required_argument, nullptr, 'd'},
        {"seed", required_argument, nullptr, kSeed},
        {"auto-tracks", no_argument, nullptr, kAuto},
        {"lockstep", no_argument, nullptr, kLockstep},
        {"lockstep-timeout", required_argument, nullptr, kLockTimeout},
        {"seabed", required_argument, nullptr, kSeabed},
        {"settle-ms", required_argument, nullptr, kSettle},
        {"sonar-channel", required_argument, nullptr, kSonar},
        {"depth-channel", required_argument, nullptr, kDepth},
        {"dvl-channel", required_argument, nullptr, kDvl},
        {"heading-channel", required_argument, nullptr, kHeading},
        {"gps-channel", required_argument, nullptr, kGps},
        {"vehicle-channel", required_argument, nullptr, kVehicle},
        {"truth-channel", required_argument, nullptr, kTruth},
        {"track-channel", required_argument, nullptr, kTrack},
        {"status-channel", required_argument, nullptr, kStatus},
        {"help", no_argument, nullptr, 'h'},
        {"version", no_argument, nullptr, 'V'},
        {nullptr, 0, nullptr, 0}};
    int o;
    char *end = nullptr;
    while ((o = getopt_long(argc, argv, "c:u:s:d:hV", opts, nullptr)) != -1) {
        switch (o) {
        case 'c':
            config = optarg;
            break;
        case 'u':
            url = optarg;
            break;
        case 's':
            speedup = std::strtod(optarg, &end);
            if (*end != '\0' || !(speedup > 0.0 && speedup <= 1000.0)) {
                std::fprintf(stderr, "covsim: --speedup must be in (0, 1000]\n");
                return 1;
            }
            break;
        case 'd':
            duration_s = std::strtod(optarg, &end);
            if (*end != '\0' || !(duration_s > 0.0)) {
                std::fprintf(stderr, "covsim: --duration must be > 0\n");
                return 1;
            }
            break;
        case kSeed:
            seed = std::strtoll(optarg, &end, 10);
            if (*end != '\0' || seed < 0) {
                std::fprintf(stderr, "covsim: --seed must be a non-negative integer\n");
                return 1;
            }
            break;
        case kAuto:
            auto_tracks = true;
            break;
        case kLockstep:
            lockstep = true;
            break;
        case kLockTimeout:
            lockstep_timeout_s = std::strtod(optarg, &end);
            if (*end != '\0' || !(lockstep_timeout_s > 0.0 && lockstep_timeout_s <= 3600.0)) {
                std::fprintf(stderr, "covsim: --lockstep-timeout '%s' must be in (0, 3600] s\n",
                             optarg);
                return 1;
            }
            break;
        case kDvl:
            ch.dvl = optarg;
            break;
        case kHeading:
            ch.heading = optarg;
            break;
        case kGps:
            ch.gps = optarg;
            break;
        case kVehicle:
            ch.vehicle = optarg;
            break;
        case kTruth:
            ch.truth = optarg;
            break;
        case kTrack:
            ch.track = optarg;
            break;
        case kStatus:
            ch.status = optarg;
            break;
        case kSeabed:
            seabed = optarg;
            break;
        case kSettle:
            settle_ms = std::strtod(optarg, &end);
            if (*end != '\0' || !(settle_ms >= 0.0 && settle_ms <= 1000.0)) {
                std::fprintf(stderr, "covsim: --settle-ms must be in [0, 1000]\n");
                return 1;
            }
            break;
        case kSonar:
            ch.sonar = optarg;
            break;
        case kDepth:
            ch.depth = optarg;
            break;
        case 'h':
            usage(stdout);
            return 0;
        case 'V':
            std::printf("covsim %s\n", COV_VERSION);
            return 0;
        default:
            usage(stderr);
            return 1;
        }
    }
    cov::sim::SimParams params;
    std::string curve;
    try {
        const toml::table root = cov::parse_toml_file(config);
        cov::sim::SimDaemonConfig dc = cov::sim::load_sim_daemon_config(root);
        params = dc.params;
        curve = dc.seabed_curve;
        if (seed >= 0)
            params.seed = static_cast<uint64_t>(seed);
        if (!seabed.empty()) {
            std::string why;
            if (!cov::sim::seabed_curve_known(root, seabed, &why))
                throw cov::ConfigError("--seabed: " + why);
            curve = seabed;
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covsim: %s\n", e.what());
        return 1;
    }
    lcm::LCM lcm(url);
    if (!lcm.good()) {
        std::fprintf(stderr, "covsim: cannot create LCM with URL '%s'\n", url.c_str());
        return 2;
    }
    cov::sim::Sim sim(params);
    Publisher pub(&lcm, ch, &sim, curve, static_cast<int64_t>(settle_ms * 1000.0));
    TrackInbox inbox;
    inbox.sim = &sim;
    lcm::Subscription *sub = lcm.subscribe(ch.track, &TrackInbox::on_track, &inbox);
    sub->setQueueCapacity(cov::kLcmQueueCapacity);
    const std::vector<cov::TrackCommand> lawnmower = cov::sim::lawnmower_tracks(params);
    size_t next_auto = 0;
    if (!cov::install_shutdown_handlers())
        return 2;

    pub.publish_sonar(false, sim.utime()); // the initial state: surfaced, off
    const int64_t wall0 = cov::monotonic_us();
    const int64_t sim0 = sim.utime();
    Lockstep lock(pub, inbox, static_cast<int64_t>(lockstep_timeout_s * 1e6));
    int64_t budget_us = 0, last_now_us = wall0;
    constexpr int64_t kLockStepUs = 100000; // as covmission: 0.1 s of simulated time per step
    cov::PeriodicTask tasks[2];
    tasks[0].period_us = 20000; // advance the simulation at 50 Hz of wall time
    tasks[0].fn = [&](int64_t now) {
        if (lockstep) {
            budget_us += static_cast<int64_t>(static_cast<double>(now - last_now_us) * speedup);
            last_now_us = now;
            budget_us = std::min<int64_t>(budget_us, 20 * kLockStepUs);
            while (budget_us >= kLockStepUs) {
                if (lock.hold(now)) {
                    budget_us = 0;
                    break;
                }
                sim.step_to(sim.utime() + kLockStepUs, pub);
                budget_us -= kLockStepUs;
            }
            if (duration_s > 0.0 && cov::dt_s(sim0, sim.utime()) >= duration_s)
                cov::request_shutdown();
            return;
        }
        if (auto_tracks && !inbox.received && sim.idle() && next_auto < lawnmower.size())
            sim.command_track(lawnmower[next_auto++]);
        const int64_t target =
            sim0 + static_cast<int64_t>(static_cast<double>(now - wall0) * speedup);
        sim.step_to(target, pub);
        if (duration_s > 0.0 && cov::dt_s(sim0, sim.utime()) >= duration_s)
            cov::request_shutdown();
    };
    tasks[1].period_us = 1000000;
    tasks[1].fn = [&](int64_t) {
        cov::sim_status_t s;
        const cov::sim::SimCounters &c = sim.counters();
        s.utime = sim.utime();
        s.speedup = speedup;
        s.track_id = sim.track_id();
        s.mode = static_cast<int8_t>(sim.mode());
        s.dvl_published = c.dvl;
        s.heading_published = c.heading;
        s.gps_published = c.gps;
        s.gps_outliers = c.gps_outliers;
        s.tracks_received = c.tracks_received;
        s.tracks_rejected = c.tracks_rejected;
        lcm.publish(ch.status, &s);
    };
    const int rc = cov::run_lcm_loop(lcm.getUnderlyingLCM(), tasks, 2, 20);
    lcm.unsubscribe(sub);
    return rc == 0 ? 0 : 2;
}
