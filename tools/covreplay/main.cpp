// covreplay - replay an LCM log through the navigation, map and planner cores
// (deterministically, on the log's own time) and compare with what it recorded.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cov/common/cli.hpp"
#include "cov/common/daemon.hpp"
#include "cov/common/toml_table.hpp"
#include "lcmlog.hpp"
#include "msgdiff.hpp"
#include "replay.hpp"
#ifdef COV_HAVE_NAV_PLOT
#include "nav_plot.hpp"
#endif
#include "replay_config.hpp"

#ifndef COV_VERSION
#define COV_VERSION "0.1.0"
#endif

namespace {

using namespace cov::replay;

bool mkdirs(const std::string &p) {
    std::string cur;
    std::stringstream ss(p);
    std::string part;
    if (!p.empty() && p[0] == '/')
        cur = "/";
    while (std::getline(ss, part, '/')) {
        if (part.empty())
            continue;
        cur += part + "/";
        if (mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST)
            return false;
    }
    return true;
}

// nav_report.json, and nav_report.png where OpenCV is built in.
bool write_nav_report(const std::string &dir, const ReplayResult &res) {
    std::ofstream js(dir + "/nav_report.json");
    js << res.nav_report.json();
    if (!js) {
        std::fprintf(stderr, "covreplay: cannot write %s/nav_report.json\n", dir.c_str());
        return false;
    }
#ifdef COV_HAVE_NAV_PLOT
    std::string err;
    if (!write_nav_plot(dir + "/nav_report.png", res.nav_report, res.nav_path, &err)) {
        std::fprintf(stderr, "covreplay: %s\n", err.c_str());
        return false;
    }
#endif
    const cov::nav::NavReportTotals t = res.nav_report.totals();
    std::printf(
        "covreplay: nav report: %lld fixes (%lld accepted, %lld gated, %lld resets, %lld "
        "refused while dived); %lld surfacings, mean NIS %.2f, %lld inside the 95 %% band\n",
        static_cast<long long>(t.fixes), static_cast<long long>(t.accepted),
        static_cast<long long>(t.gated), static_cast<long long>(t.resets),
        static_cast<long long>(t.refused), static_cast<long long>(t.surfacings),
        t.mean_surfacing_nis, static_cast<long long>(t.surfacings_in_band));
    return true;
}

struct Options {
    std::string out = "out/replay", config, golden, log;
    ConfigOverrides ov;
    Channels ch;
    bool check = false, info = false, open_loop = false, write_log = true, quiet = false;
    bool nav_report = false;
    bool config_given = false;
};

cov::cli::Program program() {
    return {"covreplay",
            COV_VERSION,
            "usage: covreplay [options] LOG\n"
            "       covreplay --info LOG",
            "Replays an LCM log (lcm-logger or covmission) through the navigation, coverage-map\n"
            "and planner cores on the log's own time, exactly as covmission wires them, and\n"
            "writes what they derive. The same log always gives the same bytes.",
            "Damage is reported (offset, channel) and skipped: garbage between events (scanned\n"
            "past to the next event), a truncated last event, messages that do not decode or\n"
            "whose fingerprint is not the channel's type; unknown channels are counted.\n"
            "Exit: 0 done (and identical with --check), 1 --check found a difference or an\n"
            "output could not be written, 2 bad usage, unreadable log or no input channels.",
            2,
            static_cast<size_t>(-1),
            true,
            false};
}

cov::cli::Setter planner(std::string *out) {
    return [out](const char *a) {
        cov::PlannerKind k;
        if (!cov::parse_planner(a, &k))
            return std::string("is not adaptive, lawnmower or overlap");
        *out = a;
        return std::string();
    };
}

cov::cli::Setter stop_rule(std::string *out) {
    return [out](const char *a) {
        cov::StopRule r;
        if (!cov::parse_stop_rule(a, &r))
            return std::string("is not expectation or confident");
        *out = a;
        return std::string();
    };
}

cov::cli::Setter channel(Channels *ch) {
    return [ch](const char *arg) {
        const std::string a = arg;
        const size_t eq = a.find('=');
        if (eq == std::string::npos || !ch->set(a.substr(0, eq), a.substr(eq + 1)))
            return std::string("is not ROLE=NAME with ROLE one of ") + Channels::roles() +
                   " and NAME 1.." + std::to_string(kMaxChannelLen) + " characters";
        return std::string();
    };
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    auto config = [o](const char *a) {
        o->config = a;
        o->config_given = true;
        return std::string();
    };
    return {
        {"out", 'o', "DIR",
         "output folder (default out/replay): replay.lcmlog (the\n"
         "derived channels), map.covmap (the final live map),\nsummary.json",
         cli::text(&o->out)},
        {"config", 'c', "FILE",
         "libcov.toml the log was made with (default: the\n"
         "repository's daemons/etc/libcov.toml if present, else\nbuilt-in defaults)",
         config},
        {"check", 0, "",
         "compare the replayed derived channels (NAV, NAV_TRAJECTORY,\n"
         "COVERAGE_TILE, COVERAGE_STATUS, MISSION, TRACK) with those\n"
         "the log recorded, field by field; report the first\n"
         "difference and exit 1 on any (channels absent from the\nlog are not compared)",
         cli::flag(&o->check)},
        {"info", 0, "",
         "list the log's channels, counts, rates, time span and\n"
         "types (by fingerprint), and any damage; replays nothing",
         cli::flag(&o->info)},
        {"open-loop", 0, "", "TRACK is an input (copied to the output); no planner",
         cli::flag(&o->open_loop)},
        {"planner", 0, "P",
         "adaptive | lawnmower | overlap (default: the log's\nMISSION, else [plan])",
         planner(&o->ov.planner)},
        {"stop-rule", 0, "R", "expectation | confident (default: the log's MISSION,\nelse [plan])",
         stop_rule(&o->ov.stop_rule)},
        {"seabed", 0, "X",
         "seabed curve of the planner (default: the log's SONAR,\nelse [map] default_curve)",
         cli::text(&o->ov.seabed)},
        {"channel", 0, "ROLE=NAME",
         "read/write role ROLE on channel NAME (repeatable); roles:\n" +
             std::string(Channels::roles()),
         channel(&o->ch)},
        {"golden", 0, "FILE",
         "also write the deterministic numbers (key value lines:\n"
         "the regression goldens of test/data)",
         cli::text(&o->golden)},
        {"no-log", 0, "", "do not write replay.lcmlog", cli::flag(&o->write_log, false)},
        {"nav-report", 0, "",
         "also write nav_report.json (every GPS fix: innovation,\n"
         "predicted covariance, NIS, accepted / gated / reset /\n"
         "refused, the inflation factor; totals: mean NIS and the\n"
         "share of surfacings inside the 95 % band) and\n"
         "nav_report.png (NIS per surfacing, track with fixes)",
         cli::flag(&o->nav_report)},
        {"quiet", 'q', "", "no progress bar, no per-problem messages", cli::flag(&o->quiet)},
    };
}

void print_problems(const std::vector<LogProblem> &ps, uint64_t count) {
    for (const auto &p : ps)
        std::fprintf(stderr, "covreplay: offset %" PRIu64 ": %s\n", p.offset, p.what.c_str());
    if (count > ps.size())
        std::fprintf(stderr, "covreplay: ... and %" PRIu64 " more problems\n", count - ps.size());
}

// --info: one channel's events, sizes, fingerprints and message-time steps.
struct ChannelInfo {
    int64_t n = 0, bytes = 0, first = 0, last = 0, other_fp = 0;
    int64_t fp = 0;
    int64_t prev_utime = 0;
    std::map<int64_t, int64_t> steps; // message-time increment (us) -> count

    void add(const LogEvent &ev) {
        const int64_t f = fingerprint(ev.data, ev.size);
        if (n == 0) {
            first = ev.timestamp;
            fp = f;
        } else if (f != fp) {
            other_fp++;
        }
        // message time (our types carry utime first): its increments show a
        // fixed-rate channel's lost messages (a recorder that fell behind)
        if (type_name_of(f) && ev.size >= 16) {
            const int64_t u = message_utime(ev.data, ev.size, 0);
            if (prev_utime > 0 && u > prev_utime)
                steps[u - prev_utime]++;
            if (u > 0)
                prev_utime = u;
        }
        n++;
        bytes += ev.size;
        last = ev.timestamp;
    }

    // The fixed-rate types (covsim's HEADING, DVL and TRUTH at every step
    // of simulated time, surfaced or not; covnav's NAV at every DVL), when
    // one message-time step covers >= 99 % of the increments: an increment
    // of k steps means k - 1 messages the log does not hold, or a pause of
    // the publisher. (GPS, SONAR, VEHICLE pause or come with events.)
    // False when the channel is not such a channel.
    bool missing(int64_t *step_us, int64_t *lost) const {
        const char *t = type_name_of(fp);
        const std::string tn = t ? t : "";
        if (tn != "cov.heading_t" && tn != "cov.dvl_t" && tn != "cov.truth_t" && tn != "cov.nav_t")
            return false;
        int64_t incs = 0, common = 0, common_n = 0;
        for (const auto &st : steps) {
            incs += st.second;
            if (st.second > common_n) {
                common = st.first;
                common_n = st.second;
            }
        }
        if (incs < 100 || common_n * 100 < incs * 99)
            return false;
        *lost = 0;
        for (const auto &st : steps) {
            const int64_t k = (st.first + common / 2) / common; // increment in steps
            if (k >= 2)
                *lost += (k - 1) * st.second;
        }
        *step_us = common;
        return true;
    }
};

// One row of the --info table; the messages it misses (0 if not fixed-rate).
int64_t print_channel_row(const std::string &name, const ChannelInfo &i) {
    const double s = static_cast<double>(i.last - i.first) * 1e-6;
    char rate[32] = "-";
    if (i.n > 1 && s > 0)
        std::snprintf(rate, sizeof rate, "%.3f", static_cast<double>(i.n - 1) / s);
    const char *t = type_name_of(i.fp);
    std::string type = t ? t : "?";
    if (i.other_fp)
        type += " (" + std::to_string(i.other_fp) + " with another fingerprint)";
    char step[32] = "-", miss[32] = "-";
    int64_t step_us = 0, lost = 0;
    if (i.missing(&step_us, &lost)) {
        std::snprintf(step, sizeof step, "%.3f", static_cast<double>(step_us) * 1e-6);
        std::snprintf(miss, sizeof miss, "%" PRId64, lost);
    }
    std::printf("%-24s %10" PRId64 " %10s %12" PRId64 " %10s %8s  %s\n", name.c_str(), i.n, rate,
                i.bytes, step, miss, type.c_str());
    return lost;
}

void print_log_damage(const LogReader &r) {
    if (r.problem_count() == 0) {
        std::printf("damage: none\n");
        return;
    }
    std::printf("damage: %" PRIu64 " garbage regions (%" PRIu64 " bytes skipped)%s\n",
                r.garbage_regions(), r.garbage_bytes(),
                r.truncated() ? ", truncated last event" : "");
    for (const auto &p : r.problems())
        std::printf("  offset %" PRIu64 ": %s\n", p.offset, p.what.c_str());
}

int run_info(const std::string &path) {
    LogReader r;
    std::string err;
    if (!r.open(path, &err)) {
        std::fprintf(stderr, "covreplay: %s\n", err.c_str());
        return 2;
    }
    std::map<std::string, ChannelInfo> m;
    LogEvent ev;
    int64_t events = 0, t0 = 0, t1 = 0;
    while (r.next(&ev)) {
        m[std::string(ev.channel)].add(ev);
        if (events == 0 || ev.timestamp < t0)
            t0 = ev.timestamp;
        if (events == 0 || ev.timestamp > t1)
            t1 = ev.timestamp;
        events++;
    }
    const double span = static_cast<double>(t1 - t0) * 1e-6;
    std::printf("%s: %" PRIu64 " bytes, %" PRId64 " events, %zu channels, time span %.3f s "
                "(timestamps %" PRId64 " .. %" PRId64 " us)\n",
                path.c_str(), r.size(), events, m.size(), span, t0, t1);
    std::printf("%-24s %10s %10s %12s %10s %8s  %s\n", "channel", "events", "rate_Hz", "bytes",
                "step_s", "missing", "type");
    int64_t missing_total = 0;
    for (const auto &kv : m)
        missing_total += print_channel_row(kv.first, kv.second);
    std::printf("fixed-rate channels: %" PRId64 " messages missing by message time%s\n",
                missing_total,
                missing_total ? " (the recorder lost them, or a publisher paused)" : "");
    print_log_damage(r);
    return 0;
}

// The options and the one LOG; -1: run, else the exit status.
int parse_options(int argc, char **argv, Options *o) {
    const cov::cli::Parsed args = cov::cli::parse(program(), option_table(o), argc, argv);
    if (args.exit)
        return args.code;
    if (args.positional.empty()) {
        std::fprintf(stderr, "covreplay: no LOG given (covreplay --help)\n");
        return 2;
    }
    if (args.positional.size() > 1) {
        std::fprintf(stderr, "covreplay: unexpected argument '%s' (one LOG only)\n",
                     args.positional[1].c_str());
        return 2;
    }
    o->log = args.positional[0];
    return -1;
}

// --config given, or the repository's; 0, or 2 when the given one is unreadable.
int resolve_config(Options *o) {
#ifdef COV_SOURCE_CONFIG
    if (!o->config_given && access(COV_SOURCE_CONFIG, R_OK) == 0)
        o->config = COV_SOURCE_CONFIG;
#endif
    if (o->config_given && access(o->config.c_str(), R_OK) != 0) {
        std::fprintf(stderr, "covreplay: --config '%s': %s\n", o->config.c_str(),
                     std::strerror(errno));
        return 2;
    }
    return 0;
}

// Opens and scans the log; false (reported) when unreadable or without an input channel.
bool open_log(const Options &o, LogReader *log, LogScan *scan) {
    std::string err;
    if (!log->open(o.log, &err)) {
        std::fprintf(stderr, "covreplay: %s\n", err.c_str());
        return false;
    }
    *scan = scan_log(*log, o.ch);
    if (scan->input_events > 0)
        return true;
    std::string seen;
    for (const auto &kv : scan->counts)
        seen += (seen.empty() ? "" : ", ") + kv.first;
    std::fprintf(stderr,
                 "covreplay: %s: none of the input channels (%s, %s, %s, %s, %s) is in the log "
                 "(%" PRId64 " events%s%s): nothing to replay\n",
                 o.log.c_str(), o.ch.dvl.c_str(), o.ch.heading.c_str(), o.ch.gps.c_str(),
                 o.ch.vehicle.c_str(), o.ch.sonar.c_str(), scan->events, seen.empty() ? "" : " on ",
                 seen.c_str());
    return false;
}

// The progress bar on a terminal, else none.
Progress progress_bar(bool bar) {
    if (!bar)
        return nullptr;
    auto last_pct = std::make_shared<int>(-1);
    return [last_pct](uint64_t off, uint64_t size) {
        const int pct = size ? static_cast<int>(100 * off / size) : 100;
        if (pct == *last_pct)
            return;
        *last_pct = pct;
        const int n = pct * 40 / 100;
        std::fprintf(stderr, "\rcovreplay [%.*s%*s] %3d%%", n,
                     "########################################", 40 - n, "", pct);
        std::fflush(stderr);
    };
}

// map.covmap, summary.json, the nav report and the golden; false if one failed (reported).
bool write_outputs(const Options &o, const Replayer &rp, const ReplayResult &res,
                   const LoadedConfig &lc) {
    bool ok = true;
    std::string err;
    if (!save_map(o.out + "/map.covmap", rp.map(), lc.cfg.origin, &err)) {
        std::fprintf(stderr, "covreplay: %s\n", err.c_str());
        ok = false;
    }
    std::ofstream js(o.out + "/summary.json");
    js << summary_json(res);
    if (!js) {
        std::fprintf(stderr, "covreplay: cannot write %s/summary.json\n", o.out.c_str());
        ok = false;
    }
    if (o.nav_report && !write_nav_report(o.out, res))
        ok = false;
    if (!o.golden.empty()) {
        std::ofstream g(o.golden);
        g << golden_text(res);
        if (!g) {
            std::fprintf(stderr, "covreplay: cannot write --golden '%s'\n", o.golden.c_str());
            ok = false;
        }
    }
    return ok;
}

void print_damage(const ReplayResult &res, const LogReader &log) {
    print_problems(res.problems, static_cast<uint64_t>(log.problem_count()));
    for (const auto &d : res.decode_failures)
        std::fprintf(stderr, "covreplay: offset %" PRIu64 ": %s: %s (skipped)\n", d.offset,
                     d.channel.c_str(), d.why.c_str());
    if (res.decode_failure_count > static_cast<int64_t>(res.decode_failures.size()))
        std::fprintf(stderr, "covreplay: ... and %" PRId64 " more decode failures\n",
                     res.decode_failure_count - static_cast<int64_t>(res.decode_failures.size()));
}

void print_result(const Options &o, const ReplayResult &res) {
    int64_t unknown_channels = 0;
    for (const auto &kv : res.channels)
        unknown_channels += kv.second.role == "unknown";
    std::printf("covreplay: %s: %" PRId64 " events (%" PRId64 " input, %" PRId64
                " unknown on %" PRId64 " channels), %" PRId64 " garbage regions, %s, %" PRId64
                " decode failures; %.1f s of log in %.3f s (x%.0f); %d decisions, %d tracks; "
                "(17) %.4f (16) %.4f; map crc32 %08x; outputs in %s/\n",
                o.log.c_str(), res.events, res.input_events, res.unknown_events, unknown_channels,
                res.garbage_regions, res.truncated ? "truncated" : "not truncated",
                res.decode_failure_count, res.log_span_s, res.wall_time_s, res.realtime_factor,
                res.decisions, res.tracks, res.criteria.mean, res.criteria.frac16, res.map_crc,
                o.out.c_str());
}

// --check: the comparison per channel; false on a difference.
bool report_check(const ReplayResult &res) {
    std::string compared;
    for (const auto &kv : res.checks) {
        if (!kv.second.present)
            continue;
        compared += (compared.empty() ? "" : ", ") + kv.first + " " +
                    std::to_string(kv.second.identical) + "/" + std::to_string(kv.second.logged);
    }
    if (compared.empty())
        compared = "nothing (no derived channel in the log)";
    if (res.identical) {
        std::printf("covreplay: --check: identical (%s)\n", compared.c_str());
        return true;
    }
    const FirstDifference &f = res.first_difference;
    std::printf("covreplay: --check: DIFFERENT: first difference on %s message #%" PRId64
                " at utime %" PRId64 " (log offset %" PRIu64 "): %s\n",
                f.channel.c_str(), f.index, f.utime, f.offset, f.field.c_str());
    std::printf("covreplay: --check: identical messages: %s\n", compared.c_str());
    return false;
}

// The replayer of the log's config; null (reported) on a bad one.
std::unique_ptr<Replayer> make_replayer(const Options &o, const LogScan &scan, LoadedConfig *lc) {
    try {
        load_replay_config(o.config, o.ov, scan, lc);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covreplay: %s%s\n", o.config.empty() ? "" : (o.config + ": ").c_str(),
                     e.what());
        return nullptr;
    }
    lc->cfg.ch = o.ch;
    lc->cfg.open_loop = o.open_loop;
    std::string err;
    std::unique_ptr<Replayer> rp = Replayer::create(lc->cfg, &err);
    if (!rp)
        std::fprintf(stderr, "covreplay: configuration: %s\n", err.c_str());
    return rp;
}

// The replay into DIR/replay.lcmlog and the outputs; the exit status.
int replay(const Options &o, LogReader &log, const LogScan &scan, Replayer *rp,
           const LoadedConfig &lc) {
    LogWriter w;
    std::string err;
    if (o.write_log && !w.open(o.out + "/replay.lcmlog", &err)) {
        std::fprintf(stderr, "covreplay: %s\n", err.c_str());
        return 1;
    }
    const bool bar = !o.quiet && isatty(STDERR_FILENO);
    ReplayResult res;
    res.input = o.log;
    if (!rp->run(log, scan, o.write_log ? &w : nullptr, &res, &err, progress_bar(bar))) {
        std::fprintf(stderr, "covreplay: %s: %s\n", o.log.c_str(), err.c_str());
        return 2;
    }
    if (bar)
        std::fprintf(stderr, "\n");
    bool ok = true;
    if (o.write_log && !w.close(&err)) {
        std::fprintf(stderr, "covreplay: %s\n", err.c_str());
        ok = false;
    }
    ok = write_outputs(o, *rp, res, lc) && ok;
    if (!o.quiet)
        print_damage(res, log);
    print_result(o, res);
    if (o.check && !report_check(res))
        return 1;
    return ok ? 0 : 1;
}

} // namespace

int main(int argc, char **argv) {
    cov::keep_freed_heap(); // else brk/munmap of freed tiles is half the replay time
    Options o;
    if (const int rc = parse_options(argc, argv, &o); rc >= 0)
        return rc;
    if (o.info)
        return run_info(o.log);
    if (const int rc = resolve_config(&o))
        return rc;
    LogReader log;
    LogScan scan;
    if (!open_log(o, &log, &scan))
        return 2;
    LoadedConfig lc;
    std::unique_ptr<Replayer> rp = make_replayer(o, scan, &lc);
    if (!rp)
        return 2;
    if (!mkdirs(o.out)) {
        std::fprintf(stderr, "covreplay: cannot create --out '%s': %s\n", o.out.c_str(),
                     std::strerror(errno));
        return 2;
    }
    return replay(o, log, scan, rp.get(), lc);
}
