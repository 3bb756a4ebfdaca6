// covmap - the coverage accumulator daemon (thin LCM shell over MapCore).
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "cov/common/cli.hpp"
#include "cov/common/daemon.hpp"
#include "cov/common/recovery.hpp"
#include "cov/common/toml_table.hpp"
#include "libcov/handles.hpp"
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

struct Options {
    std::string config_path, lcm_url, checkpoint, map_out, recover_log;
    bool no_checkpoint = false, fresh = false, checkpoint_given = false;
    cov::MapChannels ch;
};

cov::cli::Program program() {
    return {"covmap",
            COV_VERSION,
            "usage: covmap [options]",
            "Accumulates the probabilistic sidescan coverage map from NAV, SONAR, VEHICLE and\n"
            "NAV_TRAJECTORY; publishes COVERAGE_TILE and COVERAGE_STATUS; checkpoints the\n"
            "finalised (smoothed) map after every fold and restarts from it.",
            "Exit status: 0 after SIGINT/SIGTERM, 2 on bad options or configuration, 1 on a\n"
            "refused checkpoint, an LCM failure or an unwritable --map-out.",
            2,
            0,
            true,
            false};
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    cov::MapChannels &ch = o->ch;
    auto checkpoint = [o](const char *a) {
        o->checkpoint = a;
        o->checkpoint_given = true;
        return std::string();
    };
    return {
        {"config", 0, "FILE",
         "libcov.toml ([origin] and [map] tables; default " + std::string(COV_DEFAULT_CONFIG) +
             "\nif it exists, else built-in defaults)",
         cli::text(&o->config_path)},
        {"lcm-url", 0, "URL", "LCM provider (default: $LCM_DEFAULT_URL or udpm)",
         cli::text(&o->lcm_url)},
        {"checkpoint", 0, "FILE", "checkpoint path (overrides [map] checkpoint_path)", checkpoint},
        {"no-checkpoint", 0, "", "do not read or write a checkpoint", cli::flag(&o->no_checkpoint)},
        {"fresh", 0, "",
         "start from an empty map even if the checkpoint is\n"
         "missing or unreadable (default: refuse to start on a\n"
         "corrupt checkpoint)",
         cli::flag(&o->fresh)},
        {"map-out", 0, "FILE", "write the final live map here at shutdown", cli::text(&o->map_out)},
        {"recover-log", 0, "FILE",
         "the mission log lcm-logger is writing: at start, rebuild\n"
         "the map from its NAV, SONAR, VEHICLE and NAV_TRAJECTORY\n"
         "(exact after a crash; the checkpoint is then not read),\n"
         "re-send the tiles the crashed process had not sent, and\n"
         "splice the live bus in where the log ends. A missing\n"
         "log: a first start (the checkpoint is read as usual)",
         cli::text(&o->recover_log)},
        {"nav-channel", 0, "NAME", "input  (default NAV)", cli::text(&ch.nav)},
        {"sonar-channel", 0, "NAME", "input  (default SONAR)", cli::text(&ch.sonar)},
        {"vehicle-channel", 0, "NAME", "input  (default VEHICLE)", cli::text(&ch.vehicle)},
        {"trajectory-channel", 0, "NAME", "input  (default NAV_TRAJECTORY)",
         cli::text(&ch.trajectory)},
        {"resync-channel", 0, "NAME", "input  (default COVERAGE_RESYNC)", cli::text(&ch.resync)},
        {"tile-channel", 0, "NAME", "output (default COVERAGE_TILE)", cli::text(&ch.tile)},
        {"status-channel", 0, "NAME", "output (default COVERAGE_STATUS)", cli::text(&ch.status)},
        {"heartbeat-channel", 0, "NAME",
         "output (default COVMAP_STATUS: the status at 1 Hz of\n"
         "wall-clock time, counters current)",
         cli::text(&ch.heartbeat)},
    };
}

// [origin] and [map] of the config file (or the installed default), and the curves it names.
void load_config(Options *o, cov::MapDaemonConfig *cfg, cov::CurveSet *curves) {
    if (o->config_path.empty() && access(COV_DEFAULT_CONFIG, R_OK) == 0)
        o->config_path = COV_DEFAULT_CONFIG;
    toml::table root;
    std::string dir;
    if (!o->config_path.empty()) {
        root = cov::parse_toml_file(o->config_path);
        size_t slash = o->config_path.rfind('/');
        dir = slash == std::string::npos ? "." : o->config_path.substr(0, slash);
    }
    *cfg = cov::load_map_config(root, dir);
    *curves = cov::load_curves(cfg->curve_files);
    if (o->checkpoint_given)
        cfg->checkpoint_path = o->checkpoint;
    if (o->no_checkpoint)
        cfg->checkpoint_path.clear();
}

// Restores the checkpoint into core, if there is one; false: refuse to start.
bool restore_checkpoint(const std::string &path, bool fresh, cov::MapCore *core) {
    cov_grid_t *raw = nullptr;
    cov_mapfile_meta_t meta{};
    char e[512] = {0};
    const cov_status_t st = cov_mapfile_load(path.c_str(), &raw, &meta, e, sizeof e);
    if (st == COV_OK) {
        const cov::GridPtr g(raw);
        const cov::Input ok = core->restore(g.get(), meta.last_window_id, meta.utime);
        if (!ok && !fresh) {
            std::fprintf(stderr, "covmap: checkpoint %s: %s (use --fresh to start empty)\n",
                         path.c_str(), ok.reason);
            return false;
        }
        if (ok)
            std::fprintf(stderr, "covmap: restored %s (last window %lld)\n", path.c_str(),
                         (long long)meta.last_window_id);
    } else if (st == COV_EIO && access(path.c_str(), F_OK) != 0) {
        std::fprintf(stderr, "covmap: no checkpoint at %s: starting with an empty map\n",
                     path.c_str());
    } else if (!fresh) {
        std::fprintf(stderr,
                     "covmap: checkpoint %s refused: %s (use --fresh to start "
                     "with an empty map)\n",
                     path.c_str(), e);
        return false;
    } else {
        std::fprintf(stderr, "covmap: checkpoint %s refused (%s): --fresh, starting empty\n",
                     path.c_str(), e);
    }
    return true;
}

bool save_map_out(const std::string &path, cov::MapCore &core, const cov::MapDaemonConfig &cfg) {
    cov_mapfile_meta_t meta{core.last_utime(), core.last_window_id(), cfg.core.origin_lat_deg,
                            cfg.core.origin_lon_deg};
    char e[512] = {0};
    if (cov_mapfile_save(path.c_str(), core.live(), &meta, e, sizeof e) != COV_OK) {
        std::fprintf(stderr, "covmap: cannot write --map-out: %s\n", e);
        return false;
    }
    return true;
}

// Shell and loop until SIGINT/SIGTERM, then the last publication and --map-out.
int run(lcm::LCM *lcm, std::unique_ptr<cov::MapCore> core, const Options &o,
        const cov::MapDaemonConfig &cfg) {
    const cov::MapChannels &ch = o.ch;
    cov::LcmBridge bridge(
        lcm, {{ch.nav, ch.sonar, ch.vehicle, ch.trajectory, ch.resync}, {ch.tile, ch.status}});
    cov::MapShell shell(bridge.inner(), std::move(core), ch, cfg.checkpoint_path);
    if (!o.recover_log.empty() && !cov::recover_or_report("covmap", &bridge, o.recover_log))
        return 1;
    cov::PeriodicTask tasks[1];
    tasks[0].period_us = 1000000;
    tasks[0].fn = [&](int64_t) {
        shell.heartbeat();
        bridge.drain();
    };
    int rc = cov::run_lcm_loop(lcm->getUnderlyingLCM(), tasks, 1);
    shell.publish_now();
    bridge.drain();
    if (!o.map_out.empty() && !save_map_out(o.map_out, shell.core(), cfg))
        rc = 1;
    return rc == 0 ? 0 : 1;
}

} // namespace

int main(int argc, char **argv) {
    cov::RateLimitedLog::set_program("covmap");
    cov::keep_freed_heap();
    Options o;
    const cov::cli::Parsed args = cov::cli::parse(program(), option_table(&o), argc, argv);
    if (args.exit)
        return args.code;
    cov::MapDaemonConfig cfg;
    cov::CurveSet curves;
    try {
        load_config(&o, &cfg, &curves);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covmap: %s\n", e.what());
        return 2;
    }
    std::unique_ptr<cov::MapCore> core;
    try {
        core = cov::MapCore::create(cfg.core, curves);
    } catch (const cov::ConfigError &e) {
        cov::free_curves(curves);
        std::fprintf(stderr, "covmap: %s\n", e.what());
        return 2;
    }
    cov::free_curves(curves);
    const bool replay_log = !o.recover_log.empty() && access(o.recover_log.c_str(), F_OK) == 0;
    if (replay_log && !cfg.checkpoint_path.empty())
        std::fprintf(stderr,
                     "covmap: %s exists: the map is rebuilt from it, not from the "
                     "checkpoint %s\n",
                     o.recover_log.c_str(), cfg.checkpoint_path.c_str());
    if (!cfg.checkpoint_path.empty() && !replay_log &&
        !restore_checkpoint(cfg.checkpoint_path, o.fresh, core.get()))
        return 1;
    lcm::LCM lcm(o.lcm_url);
    if (!lcm.good()) {
        std::fprintf(stderr, "covmap: cannot open LCM '%s'\n", o.lcm_url.c_str());
        return 1;
    }
    if (!cov::install_shutdown_handlers()) {
        std::fprintf(stderr, "covmap: cannot install signal handlers\n");
        return 1;
    }
    return run(&lcm, std::move(core), o, cfg);
}
