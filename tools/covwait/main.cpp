// covwait - small LCM helper for scripts/live.sh.
//   covwait [--lcm-url URL] [--timeout S]          wait for MISSION done=true
//   covwait --selftest [--lcm-url URL] [--timeout S] does a publish come back?
//   covwait --map-checksum FILE...                 CRC-32 of each covmap file's grid
#include <poll.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "cov/common/cli.hpp"
#include "cov/common/daemon.hpp"
#include "cov/mission_t.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "libcov/cov.h"
#include "libcov/handles.hpp"
#include "libcov/mapfile.h"

#ifndef COV_VERSION
#define COV_VERSION "0.1.0"
#endif

namespace {

constexpr int kExitTimeout = 3; ///< nothing (or not done) before the timeout
constexpr int kExitNoLoop = 4;  ///< --selftest: our own message never came back

struct Options {
    std::string url, channel = "MISSION";
    double timeout_s = 60.0;
    bool selftest = false, checksum = false, quiet = false;
};

cov::cli::Program program() {
    return {"covwait",
            COV_VERSION,
            "usage: covwait [options]\n"
            "       covwait --selftest [--lcm-url URL] [--timeout S]\n"
            "       covwait --map-checksum FILE...",
            "Waits until covplan publishes MISSION with done = true and prints its last\n"
            "state; one line per new track on stderr unless --quiet.",
            "Exit status: 0 done / probe received / checksums printed; 1 LCM or file error;\n"
            "2 bad options; 3 timeout; 4 --selftest probe not received.",
            2,
            static_cast<size_t>(-1),
            true,
            false};
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    return {
        {"lcm-url", 0, "URL", "LCM provider (default: $LCM_DEFAULT_URL or udpm)",
         cli::text(&o->url)},
        {"channel", 0, "NAME", "mission channel (default MISSION)", cli::text(&o->channel)},
        {"timeout", 0, "S", "give up after S wall-clock seconds (default 60)",
         cli::number(&o->timeout_s, 0.0, 999999.0, "s", true)},
        {"selftest", 0, "",
         "publish a probe on a private channel and wait for it to\n"
         "come back (multicast loopback works on this host)",
         cli::flag(&o->selftest)},
        {"map-checksum", 0, "",
         "print the CRC-32 of the grid of each covmap map file\n"
         "(cov_mapfile_checksum) and its file name",
         cli::flag(&o->checksum)},
        {"quiet", 'q', "", "no progress lines", cli::flag(&o->quiet)},
    };
}

struct Watch {
    bool done = false, quiet = false;
    int64_t last_track = -2;
    cov::mission_t last;
    int64_t received = 0;
    void on_mission(const lcm::ReceiveBuffer *rb, const std::string &) {
        cov::mission_t m;
        if (!cov::decode_lcm(rb->data, rb->data_size, &m))
            return;
        received++;
        last = m;
        if (!quiet && m.track_id != last_track && (m.track_id >= 0 || m.done))
            std::fprintf(stderr, "covwait: tracks %d, mean %.4f, %s%s\n", m.tracks_done,
                         m.mean_confidence, m.done ? "DONE: " : "", m.reason.c_str());
        last_track = m.track_id;
        if (m.done)
            done = true;
    }
};

struct Probe {
    bool back = false;
    void on_probe(const lcm::ReceiveBuffer *, const std::string &) { back = true; }
};

/// Handle LCM until pred() or the deadline; false on timeout.
template <class P>
bool handle_until(lcm::LCM &lcm, int64_t deadline_us, P pred, const std::function<void()> &every) {
    int64_t next = 0;
    while (!pred()) {
        const int64_t now = cov::monotonic_us();
        if (now >= deadline_us || cov::shutdown_requested())
            return false;
        if (every && now >= next) {
            every();
            next = now + 100000;
        }
        pollfd p{lcm.getFileno(), POLLIN, 0};
        if (poll(&p, 1, 50) > 0)
            lcm.handle();
    }
    return true;
}

int checksums(const std::vector<std::string> &files) {
    int rc = 0;
    for (const std::string &f : files) {
        cov_grid_t *raw = nullptr;
        cov_mapfile_meta_t meta{};
        char err[256] = {0};
        uint32_t crc = 0;
        const cov_status_t st = cov_mapfile_load(f.c_str(), &raw, &meta, err, sizeof err);
        const cov::GridPtr g(raw);
        if (st != COV_OK) {
            std::fprintf(stderr, "covwait: %s: %s\n", f.c_str(), err[0] ? err : cov_status_str(st));
            rc = 1;
        } else if (const cov_status_t cs = cov_mapfile_checksum(g.get(), &crc); cs != COV_OK) {
            std::fprintf(stderr, "covwait: %s: checksum: %s\n", f.c_str(), cov_status_str(cs));
            rc = 1;
        } else {
            std::printf("%08x  %s\n", crc, f.c_str());
        }
    }
    return rc;
}

int selftest(lcm::LCM &lcm, const Options &o, int64_t deadline) {
    Probe p;
    const std::string ch = "COVWAIT_SELFTEST_" + std::to_string(getpid());
    lcm.subscribe(ch, &Probe::on_probe, &p);
    cov::mission_t probe;
    probe.reason = "covwait selftest";
    const bool ok = handle_until(
        lcm, deadline, [&] { return p.back; }, [&] { lcm.publish(ch, &probe); });
    if (!ok) {
        std::fprintf(stderr, "covwait: no message came back on '%s' within %.1f s\n",
                     o.url.empty() ? "(default URL)" : o.url.c_str(), o.timeout_s);
        return kExitNoLoop;
    }
    return 0;
}

int wait_done(lcm::LCM &lcm, const Options &o, int64_t deadline) {
    Watch w;
    w.quiet = o.quiet;
    lcm.subscribe(o.channel, &Watch::on_mission, &w);
    if (!handle_until(
            lcm, deadline, [&] { return w.done; }, nullptr)) {
        std::fprintf(stderr, "covwait: %s: no MISSION done=true within %.1f s (%lld messages)\n",
                     o.channel.c_str(), o.timeout_s, static_cast<long long>(w.received));
        return kExitTimeout;
    }
    std::printf("done: tracks %d, mean %.6f (17 %s), frac16 %.6f (16 %s), confident %.6f, %s\n",
                w.last.tracks_done, w.last.mean_confidence, w.last.met17 ? "met" : "not met",
                w.last.frac16, w.last.met16 ? "met" : "not met", w.last.confident_mean,
                w.last.reason.c_str());
    return 0;
}

} // namespace

int main(int argc, char **argv) {
    cov::RateLimitedLog::set_program("covwait");
    Options o;
    const cov::cli::Parsed args = cov::cli::parse(program(), option_table(&o), argc, argv);
    if (args.exit)
        return args.code;
    if (o.checksum) {
        if (args.positional.empty()) {
            std::fprintf(stderr, "covwait: --map-checksum needs map files\n");
            return 2;
        }
        return checksums(args.positional);
    }
    if (!args.positional.empty()) {
        std::fprintf(stderr, "covwait: unexpected argument '%s'\n", args.positional[0].c_str());
        return 2;
    }
    lcm::LCM lcm(o.url);
    if (!lcm.good()) {
        std::fprintf(stderr, "covwait: cannot open LCM '%s'\n", o.url.c_str());
        return 1;
    }
    if (!cov::install_shutdown_handlers())
        return 1;
    const int64_t deadline = cov::monotonic_us() + static_cast<int64_t>(o.timeout_s * 1e6);
    return o.selftest ? selftest(lcm, o, deadline) : wait_done(lcm, o, deadline);
}
