// covnav - navigation daemon: DVL + compass dead reckoning EKF, gated GPS
// updates, RTS-smoothed window at each fix. Thin shell over cov::nav::NavCore.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <vector>

#include "cov/common/cli.hpp"
#include "cov/common/daemon.hpp"
#include "cov/common/recovery.hpp"
#include "cov/common/toml_table.hpp"
#include "covnav/nav_config.hpp"
#include "covnav/nav_shell.hpp"

namespace {

struct Options {
    std::string config = COV_DEFAULT_CONFIG;
    std::string url, recover_log;
    cov::nav::NavChannels ch;
};

cov::cli::Program program() {
    return {"covnav",
            COV_VERSION,
            "Usage: covnav [OPTION]...",
            "Navigation estimator: EKF on DVL + compass dead reckoning with heading-error\n"
            "(constant + heading-dependent deviation) and DVL-scale states, chi-square gated GPS\n"
            "fixes (refused while dived), reset to GPS after a lock-out, RTS smoothing of the\n"
            "window since the previous fix, process noise inflated from the surfacings' NIS.\n"
            "Publishes NAV, NAV_TRAJECTORY (at each accepted fix), NAV_STATUS (1 Hz).",
            "Exit status: 0 on SIGINT/SIGTERM, 1 on bad options or configuration, 2 on LCM "
            "failure.",
            1,
            0,
            true,
            true};
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    cov::nav::NavChannels &ch = o->ch;
    return {
        {"config", 'c', "FILE",
         "config file ([origin], [nav]) (default " + std::string(COV_DEFAULT_CONFIG) + ")",
         cli::text(&o->config)},
        {"lcm-url", 'u', "URL", "LCM provider URL (default: LCM_DEFAULT_URL or udpm default)",
         cli::text(&o->url)},
        {"dvl-channel", 0, "NAME", "input  DVL            (default DVL)", cli::text(&ch.dvl)},
        {"heading-channel", 0, "NAME", "input  HEADING        (default HEADING)",
         cli::text(&ch.heading)},
        {"gps-channel", 0, "NAME", "input  GPS            (default GPS)", cli::text(&ch.gps)},
        {"vehicle-channel", 0, "NAME", "input  VEHICLE        (default VEHICLE)",
         cli::text(&ch.vehicle)},
        {"depth-channel", 0, "NAME", "input  DEPTH          (default DEPTH)", cli::text(&ch.depth)},
        {"nav-channel", 0, "NAME", "output NAV            (default NAV)", cli::text(&ch.nav)},
        {"trajectory-channel", 0, "NAME", "output NAV_TRAJECTORY (default NAV_TRAJECTORY)",
         cli::text(&ch.trajectory)},
        {"status-channel", 0, "NAME", "output NAV_STATUS     (default NAV_STATUS)",
         cli::text(&ch.status)},
        {"recover-log", 0, "FILE",
         "the mission log lcm-logger is writing: at start, rebuild\n"
         "the filter from its DVL, HEADING, GPS and VEHICLE (exact\n"
         "after a crash), send the NAV and NAV_TRAJECTORY the\n"
         "crashed process had not sent, then go live (a missing\n"
         "log: a first start)",
         cli::text(&o->recover_log)},
    };
}

// Recovery, then the loop until SIGINT/SIGTERM (or the end of a file:// log) with the
// status at 1 Hz: 1 if the recovery log is refused, else run_lcm_loop's 0 or -1.
int run(lcm::LCM *lcm, cov::LcmBridge *bridge, cov::nav::NavShell *shell, const Options &o) {
    if (!o.recover_log.empty() && !cov::recover_or_report("covnav", bridge, o.recover_log))
        return 1;
    cov::PeriodicTask tasks[1];
    tasks[0].period_us = 1000000;
    tasks[0].fn = [&](int64_t) {
        shell->publish_status();
        bridge->drain();
    };
    shell->publish_status();
    bridge->drain();
    const int rc = cov::run_lcm_loop(lcm->getUnderlyingLCM(), tasks, 1);
    shell->publish_status();
    bridge->drain();
    return rc;
}

} // namespace

int main(int argc, char **argv) {
    cov::RateLimitedLog::set_program("covnav");
    Options o;
    const cov::cli::Parsed args = cov::cli::parse(program(), option_table(&o), argc, argv);
    if (args.exit)
        return args.code;
    cov::nav::NavConfig cfg;
    try {
        cfg = cov::nav::load_nav_config(cov::parse_toml_file(o.config));
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covnav: %s\n", e.what());
        return 1;
    }
    lcm::LCM lcm(o.url);
    if (!lcm.good()) {
        std::fprintf(stderr, "covnav: cannot create LCM with URL '%s'\n", o.url.c_str());
        return 2;
    }
    std::unique_ptr<cov::LcmBridge> bridge;
    std::unique_ptr<cov::nav::NavShell> shell;
    try {
        const cov::nav::NavChannels &ch = o.ch;
        bridge = std::make_unique<cov::LcmBridge>(
            &lcm, cov::BridgeChannels{{ch.dvl, ch.heading, ch.gps, ch.vehicle, ch.depth},
                                      {ch.nav, ch.trajectory}});
        shell = std::make_unique<cov::nav::NavShell>(bridge->inner(), cfg.params, cfg.origin, ch);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covnav: %s\n", e.what());
        return 1;
    }
    if (!cov::install_shutdown_handlers()) {
        std::fprintf(stderr, "covnav: sigaction failed\n");
        return 2;
    }
    const int rc = run(&lcm, bridge.get(), shell.get(), o);
    shell.reset();
    bridge.reset();
    if (rc == 1) // --recover-log refused (the loop returns 0 or -1)
        return 1;
    if (rc != 0 && cov::lcm_url_is_file(o.url)) {
        std::fprintf(stderr, "covnav: end of the log %s\n", o.url.c_str());
        return 0;
    }
    if (rc != 0) {
        std::fprintf(stderr, "covnav: LCM receive failed\n");
        return 2;
    }
    return 0;
}
