// covplan - the adaptive track planner daemon (thin LCM shell over PlanCore).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "cov/common/cli.hpp"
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

struct Options {
    std::string config_path, lcm_url, planner, stop_rule, recover_log;
    double speed_mps = 0.0;
    bool quiet = false;
    cov::PlanChannels ch;
};

cov::cli::Program program() {
    return {"covplan",
            COV_VERSION,
            "usage: covplan [options]",
            "Track planner: keeps an exact mirror of covmap's map from COVERAGE_TILE (asks\n"
            "COVERAGE_RESYNC for just the tiles it lacks when COVERAGE_STATUS shows a loss),\n"
            "follows NAV, VEHICLE and NAV_TRAJECTORY, and after each track (once the smoothed\n"
            "window is folded into the map) publishes the next TRACK and a MISSION message\n"
            "(criteria, decision time). Decides once at start (first complete map), then after\n"
            "every track; when the objective is met (or the baseline plan is flown) publishes\n"
            "MISSION done=true and TRACK track_id -1. MISSION is repeated at 1 Hz as a heartbeat.",
            "Exit status: 0 after SIGINT/SIGTERM, 2 on bad options or configuration, 1 on an\n"
            "LCM failure.",
            2,
            0,
            true,
            false};
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    cov::PlanChannels &ch = o->ch;
    return {
        {"config", 0, "FILE",
         "libcov.toml ([origin], [map] workspace/objective/curves,\n[plan]; default " +
             std::string(COV_DEFAULT_CONFIG) + " if it exists,\nelse built-in defaults)",
         cli::text(&o->config_path)},
        {"lcm-url", 0, "URL", "LCM provider (default: $LCM_DEFAULT_URL or udpm)",
         cli::text(&o->lcm_url)},
        {"planner", 0, "P", "adaptive | lawnmower | overlap (default [plan] planner)",
         cli::text(&o->planner)},
        {"stop-rule", 0, "R", "expectation (criterion 17) | confident (default [plan])",
         cli::text(&o->stop_rule)},
        {"speed", 0, "MPS", "commanded speed in TRACK, 0..5 m/s (default 0: the vehicle's own)",
         cli::number(&o->speed_mps, 0.0, 5.0, "m/s")},
        {"tile-channel", 0, "NAME", "input  (default COVERAGE_TILE)", cli::text(&ch.tile)},
        {"status-channel", 0, "NAME", "input  (default COVERAGE_STATUS)", cli::text(&ch.status)},
        {"nav-channel", 0, "NAME", "input  (default NAV)", cli::text(&ch.nav)},
        {"trajectory-channel", 0, "NAME", "input  (default NAV_TRAJECTORY)",
         cli::text(&ch.trajectory)},
        {"vehicle-channel", 0, "NAME", "input  (default VEHICLE)", cli::text(&ch.vehicle)},
        {"resync-channel", 0, "NAME", "output (default COVERAGE_RESYNC)", cli::text(&ch.resync)},
        {"track-channel", 0, "NAME", "output (default TRACK)", cli::text(&ch.track)},
        {"mission-channel", 0, "NAME", "output (default MISSION)", cli::text(&ch.mission)},
        {"recover-log", 0, "FILE",
         "the mission log lcm-logger is writing: at start, rebuild\n"
         "the mirror and the decisions from its COVERAGE_TILE,\n"
         "COVERAGE_STATUS, NAV, VEHICLE and NAV_TRAJECTORY (exact\n"
         "after a crash), send a TRACK the crashed process had not\n"
         "sent, then go live (a missing log: a first start)",
         cli::text(&o->recover_log)},
        {"quiet", 'q', "", "no line per decision on stderr", cli::flag(&o->quiet)},
    };
}

// The planner's config: the workspace, objective and curve are covmap's (plan on
// the same ones), then [plan], then --planner and --stop-rule; the sequencer's
// [plan] keys and the mirror's cold tiles ([map]) into *shell. Throws ConfigError.
cov::PlanConfig load_config(Options o, cov::PlanShellOptions *shell) {
    if (o.config_path.empty() && access(COV_DEFAULT_CONFIG, R_OK) == 0)
        o.config_path = COV_DEFAULT_CONFIG;
    toml::table root;
    std::string dir;
    if (!o.config_path.empty()) {
        root = cov::parse_toml_file(o.config_path);
        size_t slash = o.config_path.rfind('/');
        dir = slash == std::string::npos ? "." : o.config_path.substr(0, slash);
    }
    cov::MapDaemonConfig md = cov::load_map_config(root, dir);
    std::vector<double> ws = md.core.workspace_xy_m;
    if (ws.empty()) { // covmap's default: the whole grid
        const double x0 = md.core.origin_x_m, y0 = md.core.origin_y_m;
        const double x1 = x0 + md.core.width_m, y1 = y0 + md.core.height_m;
        ws = {x0, y0, x1, y0, x1, y1, x0, y1};
    }
    cov::PlanConfig pc = cov::load_plan_config(root, ws, md.core.objective);
    pc.holes_xy_m = md.core.holes_xy_m;
    pc.survey_heading_rad = cov::survey_heading_rad(md.core);
    shell->sequencer = cov::load_sequencer_config(root);
    shell->mirror_cold_after_s = md.core.cold_after_s;
    shell->mirror_cold_cache_tiles = md.core.cold_cache_tiles;
    // as covmission: plan with the seabed curve the map uses
    auto f = md.curve_files.find(md.core.default_curve);
    pc.curve = f != md.curve_files.end() ? f->second : md.core.default_curve;
    if (!o.planner.empty() && !cov::parse_planner(o.planner, &pc.planner))
        throw cov::ConfigError("--planner '" + o.planner +
                               "' is not adaptive, lawnmower or overlap");
    if (!o.stop_rule.empty() && !cov::parse_stop_rule(o.stop_rule, &pc.stop_rule))
        throw cov::ConfigError("--stop-rule '" + o.stop_rule + "' is not expectation or confident");
    return pc;
}

void print_counters(const cov::PlanShell &shell) {
    const cov::PlanShellCounters &k = shell.counters();
    std::fprintf(stderr,
                 "covplan: %s; %lld decisions, %lld tiles (%lld gaps, %lld invalid), "
                 "%lld resync requests, %lld status mismatches, %lld track re-sends, "
                 "%lld rejected, %lld undecodable\n",
                 shell.done() ? "mission done" : "stopped before the mission was done",
                 (long long)k.decisions, (long long)k.tiles, (long long)k.tile_gaps,
                 (long long)k.tiles_invalid, (long long)k.resync_requests,
                 (long long)k.status_mismatches, (long long)k.track_resends, (long long)k.rejected,
                 (long long)k.decode_failures);
}

// Shell and loop until SIGINT/SIGTERM; the exit status.
int run(lcm::LCM *lcm, std::unique_ptr<cov::PlanCore> core, cov::PlanShellOptions opt,
        const Options &o) {
    const cov::PlanChannels &ch = o.ch;
    opt.speed_mps = o.speed_mps;
    opt.log_decisions = !o.quiet;
    cov::LcmBridge bridge(lcm,
                          {{ch.tile, ch.status, ch.nav, ch.vehicle, ch.trajectory}, {ch.track}});
    cov::PlanShell shell(bridge.inner(), std::move(core), ch, opt);
    if (!o.recover_log.empty() && !cov::recover_or_report("covplan", &bridge, o.recover_log))
        return 1;
    cov::PeriodicTask tasks[1];
    tasks[0].period_us = 100000; // resync retries, track re-sends, 1 Hz heartbeat
    tasks[0].fn = [&](int64_t now) {
        shell.tick(now);
        bridge.drain();
    };
    shell.tick(cov::monotonic_us());
    bridge.drain();
    const int rc = cov::run_lcm_loop(lcm->getUnderlyingLCM(), tasks, 1);
    print_counters(shell);
    return rc == 0 ? 0 : 1;
}

} // namespace

int main(int argc, char **argv) {
    cov::RateLimitedLog::set_program("covplan");
    cov::keep_freed_heap();
    Options o;
    const cov::cli::Parsed args = cov::cli::parse(program(), option_table(&o), argc, argv);
    if (args.exit)
        return args.code;
    cov::PlanConfig pc;
    cov::PlanShellOptions opt;
    std::unique_ptr<cov::PlanCore> core;
    try {
        pc = load_config(o, &opt);
        core = cov::PlanCore::create(pc);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covplan: %s\n", e.what());
        return 2;
    }
    lcm::LCM lcm(o.lcm_url);
    if (!lcm.good()) {
        std::fprintf(stderr, "covplan: cannot open LCM '%s'\n", o.lcm_url.c_str());
        return 1;
    }
    if (!cov::install_shutdown_handlers()) {
        std::fprintf(stderr, "covplan: cannot install signal handlers\n");
        return 1;
    }
    return run(&lcm, std::move(core), opt, o);
}
