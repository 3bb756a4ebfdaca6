// covmap - the coverage accumulator daemon (thin LCM shell over MapCore).
#include <getopt.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "cov/common/daemon.hpp"
#include "cov/common/recovery.hpp"
#include "cov/common/toml_table.hpp"
#include "libcov/mapfile.h"
#include "map_config.hpp"
#include "map_shell.hpp"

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
        "usage: covmap [options]\n"
        "Accumulates the probabilistic sidescan coverage map from NAV, SONAR, VEHICLE and\n"
        "NAV_TRAJECTORY; publishes COVERAGE_TILE and COVERAGE_STATUS; checkpoints the\n"
        "finalised (smoothed) map after every fold and restarts from it.\n"
        "\n"
        "  --config FILE           libcov.toml ([origin] and [map] tables; default %s\n"
        "                          if it exists, else built-in defaults)\n"
        "  --lcm-url URL           LCM provider (default: $LCM_DEFAULT_URL or udpm)\n"
        "  --checkpoint FILE       checkpoint path (overrides [map] checkpoint_path)\n"
        "  --no-checkpoint         do not read or write a checkpoint\n"
        "  --fresh                 start from an empty map even if the checkpoint is\n"
        "                          missing or unreadable (default: refuse to start on a\n"
        "                          corrupt checkpoint)\n"
        "  --map-out FILE          write the final live map here at shutdown\n"
        "  --recover-log FILE      the mission log lcm-logger is writing: at start, rebuild\n"
        "                          the map from its NAV, SONAR, VEHICLE and NAV_TRAJECTORY\n"
        "                          (exact after a crash; the checkpoint is then not read),\n"
        "                          re-send the tiles the crashed process had not sent, and\n"
        "                          splice the live bus in where the log ends. A missing\n"
        "                          log: a first start (the checkpoint is read as usual)\n"
        "  --nav-channel NAME      (NAV)            --sonar-channel NAME   (SONAR)\n"
        "  --vehicle-channel NAME  (VEHICLE)        --trajectory-channel NAME (NAV_TRAJECTORY)\n"
        "  --tile-channel NAME     (COVERAGE_TILE)  --status-channel NAME  (COVERAGE_STATUS)\n"
        "  --resync-channel NAME   (COVERAGE_RESYNC)  --heartbeat-channel NAME (COVMAP_STATUS:\n"
        "                          the status at 1 Hz of wall-clock time, counters current)\n"
        "  -h, --help              this help         --version   print the version\n",
        COV_DEFAULT_CONFIG);
}

} // namespace

int main(int argc, char **argv) {
    cov::RateLimitedLog::set_program("covmap");
    cov::keep_freed_heap();
    std::string config_path, lcm_url, checkpoint, map_out, recover_log;
    bool no_checkpoint = false, fresh = false, checkpoint_given = false;
    cov::MapChannels ch;
    enum {
        O_CONFIG = 256,
        O_URL,
        O_CKPT,
        O_NOCKPT,
        O_FRESH,
        O_MAPOUT,
        O_NAV,
        O_SONAR,
        O_VEH,
        O_TRAJ,
        O_TILE,
        O_STATUS,
        O_RESYNC,
        O_HEARTBEAT,
        O_VERSION,
        O_RECOVER
    };
    static const option opts[] = {{"config", required_argument, nullptr, O_CONFIG},
                                  {"lcm-url", required_argument, nullptr, O_URL},
                                  {"checkpoint", required_argument, nullptr, O_CKPT},
                                  {"no-checkpoint", no_argument, nullptr, O_NOCKPT},
                                  {"fresh", no_argument, nullptr, O_FRESH},
                                  {"map-out", required_argument, nullptr, O_MAPOUT},
                                  {"recover-log", required_argument, nullptr, O_RECOVER},
                                  {"nav-channel", required_argument, nullptr, O_NAV},
                                  {"sonar-channel", required_argument, nullptr, O_SONAR},
                                  {"vehicle-channel", required_argument, nullptr, O_VEH},
                                  {"trajectory-channel", required_argument, nullptr, O_TRAJ},
                                  {"tile-channel", required_argument, nullptr, O_TILE},
                                  {"status-channel", required_argument, nullptr, O_STATUS},
                                  {"resync-channel", required_argument, nullptr, O_RESYNC},
                                  {"heartbeat-channel", required_argument, nullptr, O_HEARTBEAT},
                                  {"help", no_argument, nullptr, 'h'},
                                  {"version", no_argument, nullptr, O_VERSION},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, nullptr)) != -1) {
        switch (c) {
        case O_CONFIG:
            config_path = optarg;
            break;
        case O_URL:
            lcm_url = optarg;
            break;
        case O_CKPT:
            checkpoint = optarg;
            checkpoint_given = true;
            break;
        case O_NOCKPT:
            no_checkpoint = true;
            break;
        case O_FRESH:
            fresh = true;
            break;
        case O_MAPOUT:
            map_out = optarg;
            break;
        case O_RECOVER:
            recover_log = optarg;
            break;
        case O_NAV:
            ch.nav = optarg;
            break;
        case O_SONAR:
            ch.sonar = optarg;
            break;
        case O_VEH:
            ch.vehicle = optarg;
            break;
        case O_TRAJ:
            ch.trajectory = optarg;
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
        case O_HEARTBEAT:
            ch.heartbeat = optarg;
            break;
        case 'h':
            usage(stdout);
            return 0;
        case O_VERSION:
            std::printf("covmap %s\n", COV_VERSION);
            return 0;
        default:
            usage(stderr);
            return 2;
        }
    }
    if (optind < argc) {
        std::fprintf(stderr, "covmap: unexpected argument '%s'\n", argv[optind]);
        return 2;
    }

    cov::MapDaemonConfig cfg;
    cov::CurveSet curves;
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
        cfg = cov::load_map_config(root, dir);
        curves = cov::load_curves(cfg.curve_files);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covmap: %s\n", e.what());
        return 2;
    }
    if (checkpoint_given)
        cfg.checkpoint_path = checkpoint;
    if (no_checkpoint)
        cfg.checkpoint_path.clear();

    std::unique_ptr<cov::MapCore> core;
    try {
        core = cov::MapCore::create(cfg.core, curves);
    } catch (const cov::ConfigError &e) {
        cov::free_curves(curves);
        std::fprintf(stderr, "covmap: %s\n", e.what());
        return 2;
    }
    cov::free_curves(curves);
    const bool replay_log = !recover_log.empty() && access(recover_log.c_str(), F_OK) == 0;
    if (replay_log && !cfg.checkpoint_path.empty())
        std::fprintf(stderr,
                     "covmap: %s exists: the map is rebuilt from it, not from the "
                     "checkpoint %s\n",
                     recover_log.c_str(), cfg.checkpoint_path.c_str());
    if (!cfg.checkpoint_path.empty() && !replay_log) {
        cov_grid_t *g = nullptr;
        cov_mapfile_meta_t meta{};
        char e[512] = {0};
        cov_status_t st = cov_mapfile_load(cfg.checkpoint_path.c_str(), &g, &meta, e, sizeof e);
        if (st == COV_OK) {
            const cov::Input ok = core->restore(g, meta.last_window_id, meta.utime);
            cov_grid_destroy(g);
            if (!ok && !fresh) {
                std::fprintf(stderr, "covmap: checkpoint %s: %s (use --fresh to start empty)\n",
                             cfg.checkpoint_path.c_str(), ok.reason);
                return 1;
            }
            if (ok)
                std::fprintf(stderr, "covmap: restored %s (last window %lld)\n",
                             cfg.checkpoint_path.c_str(), (long long)meta.last_window_id);
        } else if (st == COV_EIO && access(cfg.checkpoint_path.c_str(), F_OK) != 0) {
            std::fprintf(stderr, "covmap: no checkpoint at %s: starting with an empty map\n",
                         cfg.checkpoint_path.c_str());
        } else if (!fresh) {
            std::fprintf(stderr,
                         "covmap: checkpoint %s refused: %s (use --fresh to start "
                         "with an empty map)\n",
                         cfg.checkpoint_path.c_str(), e);
            return 1;
        } else {
            std::fprintf(stderr, "covmap: checkpoint %s refused (%s): --fresh, starting empty\n",
                         cfg.checkpoint_path.c_str(), e);
        }
    }

    lcm::LCM lcm(lcm_url);
    if (!lcm.good()) {
        std::fprintf(stderr, "covmap: cannot open LCM '%s'\n", lcm_url.c_str());
        return 1;
    }
    if (!cov::install_shutdown_handlers()) {
        std::fprintf(stderr, "covmap: cannot install signal handlers\n");
        return 1;
    }
    int rc;
    {
        cov::LcmBridge bridge(
            &lcm, {{ch.nav, ch.sonar, ch.vehicle, ch.trajectory, ch.resync}, {ch.tile, ch.status}});
        cov::MapShell shell(bridge.inner(), std::move(core), ch, cfg.checkpoint_path);
        if (!recover_log.empty() && !cov::recover_or_report("covmap", &bridge, recover_log))
            return 1;
        cov::PeriodicTask tasks[1];
        tasks[0].period_us = 1000000;
        tasks[0].fn = [&](int64_t) {
            shell.heartbeat();
            bridge.drain();
        };
        rc = cov::run_lcm_loop(lcm.getUnderlyingLCM(), tasks, 1);
        shell.publish_now();
        bridge.drain();
        if (!map_out.empty()) {
            cov_mapfile_meta_t meta{shell.core().last_utime(), shell.core().last_window_id(),
                                    cfg.core.origin_lat_deg, cfg.core.origin_lon_deg};
            char e[512] = {0};
            if (cov_mapfile_save(map_out.c_str(), shell.core().live(), &meta, e, sizeof e) !=
                COV_OK) {
                std::fprintf(stderr, "covmap: cannot write --map-out: %s\n", e);
                rc = 1;
            }
        }
    }
    return rc == 0 ? 0 : 1;
}
