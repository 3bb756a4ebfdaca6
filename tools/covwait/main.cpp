// covwait - small LCM helper for scripts/live.sh.
//   covwait [--lcm-url URL] [--timeout S]          wait for MISSION done=true
//   covwait --selftest [--lcm-url URL] [--timeout S] does a publish come back?
//   covwait --map-checksum FILE...                 CRC-32 of each covmap file's grid
#include <getopt.h>
#include <poll.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "cov/common/daemon.hpp"
#include "cov/mission_t.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "libcov/cov.h"
#include "libcov/mapfile.h"

#ifndef COV_VERSION
#define COV_VERSION "0.1.0"
#endif

namespace {

constexpr int kExitTimeout = 3; ///< nothing (or not done) before the timeout
constexpr int kExitNoLoop = 4;  ///< --selftest: our own message never came back

void usage(FILE *f) {
    std::fprintf(f,
                 "usage: covwait [options]\n"
                 "       covwait --selftest [--lcm-url URL] [--timeout S]\n"
                 "       covwait --map-checksum FILE...\n"
                 "Waits until covplan publishes MISSION with done = true and prints its last\n"
                 "state; one line per new track on stderr unless --quiet.\n"
                 "\n"
                 "  --lcm-url URL       LCM provider (default: $LCM_DEFAULT_URL or udpm)\n"
                 "  --channel NAME      mission channel (default MISSION)\n"
                 "  --timeout S         give up after S wall-clock seconds (default 60)\n"
                 "  --selftest          publish a probe on a private channel and wait for it to\n"
                 "                      come back (multicast loopback works on this host)\n"
                 "  --map-checksum      print the CRC-32 of the grid of each covmap map file\n"
                 "                      (cov_mapfile_checksum) and its file name\n"
                 "  -q, --quiet         no progress lines\n"
                 "  -h, --help          this help     --version   print the version\n"
                 "\n"
                 "Exit status: 0 done / probe received / checksums printed; 1 LCM or file error;\n"
                 "2 bad options; 3 timeout; 4 --selftest probe not received.\n");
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

int checksums(int argc, char **argv, int first) {
    int rc = 0;
    for (int i = first; i < argc; i++) {
        cov_grid_t *g = nullptr;
        cov_mapfile_meta_t meta{};
        char err[256] = {0};
        uint32_t crc = 0;
        if (cov_mapfile_load(argv[i], &g, &meta, err, sizeof err) != COV_OK ||
            cov_mapfile_checksum(g, &crc) != COV_OK) {
            std::fprintf(stderr, "covwait: %s: %s\n", argv[i], err[0] ? err : "no checksum");
            rc = 1;
        } else {
            std::printf("%08x  %s\n", crc, argv[i]);
        }
        cov_grid_destroy(g);
    }
    return rc;
}

} // namespace

int main(int argc, char **argv) {
    cov::RateLimitedLog::set_program("covwait");
    std::string url, channel = "MISSION";
    double timeout_s = 60.0;
    bool selftest = false, checksum = false, quiet = false;
    enum { O_URL = 256, O_CH, O_TIMEOUT, O_SELF, O_SUM, O_VERSION };
    static const option opts[] = {{"lcm-url", required_argument, nullptr, O_URL},
                                  {"channel", required_argument, nullptr, O_CH},
                                  {"timeout", required_argument, nullptr, O_TIMEOUT},
                                  {"selftest", no_argument, nullptr, O_SELF},
                                  {"map-checksum", no_argument, nullptr, O_SUM},
                                  {"quiet", no_argument, nullptr, 'q'},
                                  {"help", no_argument, nullptr, 'h'},
                                  {"version", no_argument, nullptr, O_VERSION},
                                  {nullptr, 0, nullptr, 0}};
    int c;
    char *end = nullptr;
    while ((c = getopt_long(argc, argv, "qh", opts, nullptr)) != -1) {
        switch (c) {
        case O_URL:
            url = optarg;
            break;
        case O_CH:
            channel = optarg;
            break;
        case O_TIMEOUT:
            timeout_s = std::strtod(optarg, &end);
            if (*end != '\0' || !(timeout_s > 0 && timeout_s < 1e6)) {
                std::fprintf(stderr, "covwait: --timeout must be > 0 seconds\n");
                return 2;
            }
            break;
        case O_SELF:
            selftest = true;
            break;
        case O_SUM:
            checksum = true;
            break;
        case 'q':
            quiet = true;
            break;
        case 'h':
            usage(stdout);
            return 0;
        case O_VERSION:
            std::printf("covwait %s\n", COV_VERSION);
            return 0;
        default:
            usage(stderr);
            return 2;
        }
    }
    if (checksum) {
        if (optind >= argc) {
            std::fprintf(stderr, "covwait: --map-checksum needs map files\n");
            return 2;
        }
        return checksums(argc, argv, optind);
    }
    if (optind < argc) {
        std::fprintf(stderr, "covwait: unexpected argument '%s'\n", argv[optind]);
        return 2;
    }
    lcm::LCM lcm(url);
    if (!lcm.good()) {
        std::fprintf(stderr, "covwait: cannot open LCM '%s'\n", url.c_str());
        return 1;
    }
    if (!cov::install_shutdown_handlers())
        return 1;
    const int64_t deadline = cov::monotonic_us() + static_cast<int64_t>(timeout_s * 1e6);
    if (selftest) {
        Probe p;
        const std::string ch = "COVWAIT_SELFTEST_" + std::to_string(getpid());
        lcm.subscribe(ch, &Probe::on_probe, &p);
        cov::mission_t probe;
        probe.reason = "covwait selftest";
        const bool ok = handle_until(
            lcm, deadline, [&] { return p.back; }, [&] { lcm.publish(ch, &probe); });
        if (!ok) {
            std::fprintf(stderr, "covwait: no message came back on '%s' within %.1f s\n",
                         url.empty() ? "(default URL)" : url.c_str(), timeout_s);
            return kExitNoLoop;
        }
        return 0;
    }
    Watch w;
    w.quiet = quiet;
    lcm.subscribe(channel, &Watch::on_mission, &w);
    if (!handle_until(
            lcm, deadline, [&] { return w.done; }, nullptr)) {
        std::fprintf(stderr, "covwait: %s: no MISSION done=true within %.1f s (%lld messages)\n",
                     channel.c_str(), timeout_s, static_cast<long long>(w.received));
        return kExitTimeout;
    }
    std::printf("done: tracks %d, mean %.6f (17 %s), frac16 %.6f (16 %s), confident %.6f, %s\n",
                w.last.tracks_done, w.last.mean_confidence, w.last.met17 ? "met" : "not met",
                w.last.frac16, w.last.met16 ? "met" : "not met", w.last.confident_mean,
                w.last.reason.c_str());
    return 0;
}
