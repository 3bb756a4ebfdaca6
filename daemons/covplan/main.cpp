// covplan - the adaptive track planner daemon (thin LCM shell over PlanCore).
#include <getopt.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cov/common/daemon.hpp"
#include "cov/common/recovery.hpp"
#include "cov/common/toml_table.hpp"
#include "map_config.hpp"
#include "plan_config.hpp"
#include "plan_shell.hpp"

#ifndef COV_VERSION
#define COV_VERSION "0.1.0"
#endif
#ifndef COV_DEFAULT_CONFIG
#define COV_DEFAULT_CONFIG "/etc/libcov/libcov.toml"
#endif

namespace {

void usage(FILE *f) {
    std::fprintf(
        f,
        "usage: covplan [options]\n"
        "Track planner: keeps an exact mirror of covmap's map from COVERAGE_TILE (asks\n"
        "COVERAGE_RESYNC for a full batch when a tile is lost), follows NAV, VEHICLE and\n"
        "NAV_TRAJECTORY, and after each track (once the smoothed window is folded into the\n"
        "map) publishes the next TRACK and a MISSION message (criteria, decision time).\n"
        "Decides once at start (first complete map), then after every track; when the\n"
        "objective is met (or the baseline plan is flown) publishes MISSION done=true and\n"
        "TRACK track_id -1. MISSION is repeated at 1 Hz as a heartbeat.\n"
        "\n"
        "  --config FILE           libcov.toml ([origin], [map] workspace/objective/curves,\n"
        "                          [plan]; default %s if it exists,\n"
        "                          else built-in defaults)\n"
        "  --lcm-url URL           LCM provider (default: $LCM_DEFAULT_URL or udpm)\n"
        "  --planner P             adaptive | lawnmower | overlap (default [plan] planner)\n"
        "  --stop-rule R           expectation (criterion 17) | confident (default [plan])\n"
        "  --speed MPS             commanded speed in TRACK (default 0: the vehicle's own)\n"
        "  --tile-channel NAME     (COVERAGE_TILE)     --status-channel NAME (COVERAGE_STATUS)\n"
        "  --resync-channel NAME   (COVERAGE_RESYNC)   --nav-channel NAME    (NAV)\n"
        "  --trajectory-channel NAME (NAV_TRAJECTORY)  --vehicle-channel NAME (VEHICLE)\n"
        "  --track-channel NAME    (TRACK)             --mission-channel NAME (MISSION)\n"
        "  --recover-log FILE      the mission log lcm-logger is writing: at start, rebuild\n"
        "                          the mirror and the decisions from its COVERAGE_TILE,\n"
        "                          COVERAGE_STATUS, NAV, VEHICLE and NAV_TRAJECTORY (exact\n"
        "                          after a crash), send a TRACK the crashed process had not\n"
        "                          sent, then go live (a missing log: a first start)\n"
        "  -q, --quiet             no line per decision on stderr\n"
        "  -h, --help              this help           --version   print the version\n"
        "\n"
        "Exit status: 0 after SIGINT/SIGTERM, 2 on bad options or configuration, 1 on an\n"
        "LCM failure.\n",
        COV_DEFAULT_CONFIG);
}

} // namespace

int main(int argc, char **argv) {
    cov::RateLimitedLog::set_program("covplan");
    cov::keep_freed_heap();
    std::string config_path, lcm_url, planner, stop_rule, recover_log;
    double speed = 0.0;
    bool quiet = false;
    cov::PlanChannels ch;
    enum {
        O_CONFIG = 256,
        O_URL,
        O_PLANNER,
        O_STOP,
        O_SPEED,
        O_TILE,
        O_STATUS,
        O_RESYNC,
        O_NAV,
        O_TRAJ,
        O_VEH,
        O_TRACK,
        O_MISSION,
        O_VERSION,
        O_RECOVER
    };
    static const option opts[] = {{"config", required_argument, nullptr, O_CONFIG},
                                  {"lcm-url", required_argument, nullptr, O_URL},
                                  {"planner", required_argument, nullptr, O_PLANNER},
                                  {"stop-rule", required_argument, nullptr, O_STOP},
                                  {"speed", required_argument, nullptr, O_SPEED},
                                  {"tile-channel", required_argument, nullptr, O_TILE},
                                  {"status-channel", required_argument, nullptr, O_STATUS},
                                  {"resync-channel", required_argument, nullptr, O_RESYNC},
                                  {"nav-channel", required_argument, nullptr, O_NAV},
                                  {"trajectory-channel", required_argument, nullptr, O_TRAJ},
                                  {"vehicle-channel", required_argument, nullptr, O_VEH},
                                  {"track-channel", required_argument, nullptr, O_TRACK},
                                  {"mission-channel", required_argument, nullptr, O_MISSION},
                                  {"recover-log", required_argument, nullptr, O_RECOVER},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {"version", no_argument, nullptr, O_VERSION},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    char *end = nullptr;
    while ((c = getopt_long(argc, argv, "hq", opts, nullptr)) != -1) {
        switch (c) {
        case O_CONFIG:
            config_path = optarg;
            break;
        case O_URL:
            lcm_url = optarg;
            break;
        case O_PLANNER:
            planner = optarg;
            break;
        case O_STOP:
            stop_rule = optarg;
            break;
        case O_SPEED:
            speed = std::strtod(optarg, &end);
            if (*end != '\0' || !(speed >= 0.0 && speed <= 5.0)) {
                std::fprintf(stderr, "covplan: --speed must be in [0, 5] m/s\n");
                return 2;
            }
            break;
        case O_TILE:
            ch.tile = optarg;
            break;
        case O_STATUS:
            ch.status = optarg;
            break;
        case O_RESYNC:
            ch.resync = optarg;
            break;
        case O_NAV:
            ch.nav = optarg;
            break;
        case O_TRAJ:
            ch.trajectory = optarg;
            break;
        case O_VEH:
            ch.vehicle = optarg;
            break;
        case O_TRACK:
            ch.track = optarg;
            break;
        case O_MISSION:
            ch.mission = optarg;
            break;
        case O_RECOVER:
            recover_log = optarg;
            break;
        case 'q':
            quiet = true;
            break;
        case 'h':
            usage(stdout);
            return 0;
        case O_VERSION:
            std::printf("covplan %s\n", COV_VERSION);
            return 0;
        default:
            usage(stderr);
            return 2;
        }
    }
    if (optind < argc) {
        std::fprintf(stderr, "covplan: unexpected argument '%s'\n", argv[optind]);
        return 2;
    }

    cov::PlanConfig pc;
    cov::SequencerConfig sc;
    try {
        if (config_path.empty() && access(COV_DEFAULT_CONFIG, R_OK) == 0)
            config_path = COV_DEFAULT_CONFIG;
        toml::table root;
        std::string dir;
        if (!config_path.empty()) {
            root = cov::parse_toml_file(config_path);
            size_t slash = config_path.rfind('/');
            dir = slash == std::string::npos ? "." : config_path.substr(0, slash);
        }
        // the workspace, objective and curve are covmap's: plan on the same ones
        cov::MapDaemonConfig md = cov::load_map_config(root, dir);
        std::vector<double> ws = md.core.workspace_xy_m;
        if (ws.empty()) { // covmap's default: the whole grid
            const double x0 = md.core.origin_x_m, y0 = md.core.origin_y_m;
            const double x1 = x0 + md.core.width_m, y1 = y0 + md.core.height_m;
            ws = {x0, y0, x1, y0, x1, y1, x0, y1};
        }
        pc = cov::load_plan_config(root, ws, md.core.objective);
        sc = cov::load_sequencer_config(root);
        // as covmission: plan with the seabed curve the map uses
        auto f = md.curve_files.find(md.core.default_curve);
        pc.curve = f != md.curve_files.end() ? f->second : md.core.default_curve;
        if (!planner.empty() && !cov::parse_planner(planner, &pc.planner))
            throw cov::ConfigError("--planner '" + planner +
                                   "' is not adaptive, lawnmower or overlap");
        if (!stop_rule.empty() && !cov::parse_stop_rule(stop_rule, &pc.stop_rule))
            throw cov::ConfigError("--stop-rule '" + stop_rule +
                                   "' is not expectation or confident");
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covplan: %s\n", e.what());
        return 2;
    }
    std::string err;
    auto core = cov::PlanCore::create(pc, &err);
    if (!core) {
        std::fprintf(stderr, "covplan: %s\n", err.c_str());
        return 2;
    }

    lcm::LCM lcm(lcm_url);
    if (!lcm.good()) {
        std::fprintf(stderr, "covplan: cannot open LCM '%s'\n", lcm_url.c_str());
        return 1;
    }
    if (!cov::install_shutdown_handlers()) {
        std::fprintf(stderr, "covplan: cannot install signal handlers\n");
        return 1;
    }
    int rc;
    {
        cov::PlanShellOptions opt;
        opt.speed_mps = speed;
        opt.log_decisions = !quiet;
        opt.sequencer = sc;
        cov::LcmBridge bridge(
            &lcm, {{ch.tile, ch.status, ch.nav, ch.vehicle, ch.trajectory}, {ch.track}});
        cov::PlanShell shell(bridge.inner(), std::move(core), ch, opt);
        if (!recover_log.empty() && !cov::recover_or_report("covplan", &bridge, recover_log))
            return 1;
        cov::PeriodicTask tasks[1];
        tasks[0].period_us = 100000; // resync retries, track re-sends, 1 Hz heartbeat
        tasks[0].fn = [&](int64_t now) {
            shell.tick(now);
            bridge.drain();
        };
        shell.tick(cov::monotonic_us());
        bridge.drain();
        rc = cov::run_lcm_loop(lcm.getUnderlyingLCM(), tasks, 1);
        const cov::PlanShellCounters &k = shell.counters();
        std::fprintf(stderr,
                     "covplan: %s; %lld decisions, %lld tiles (%lld gaps, %lld invalid), "
                     "%lld resync requests, %lld status mismatches, %lld track re-sends, "
                     "%lld rejected, %lld undecodable\n",
                     shell.done() ? "mission done" : "stopped before the mission was done",
                     (long long)k.decisions, (long long)k.tiles, (long long)k.tile_gaps,
                     (long long)k.tiles_invalid, (long long)k.resync_requests,
                     (long long)k.status_mismatches, (long long)k.track_resends,
                     (long long)k.rejected, (long long)k.decode_failures);
    }
    return rc == 0 ? 0 : 1;
}
