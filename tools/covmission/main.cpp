// covmission - closed-loop survey missions on a virtual clock (deterministic
// for a seed): simulator + covnav + covmap + covplan cores in one process.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cov/common/cli.hpp"
#include "cov/common/daemon.hpp"
#include "cov/common/toml_table.hpp"
#include "covnav/nav_config.hpp"
#include "covsim/sim_config.hpp"
#include "libcov/handles.hpp"
#include "libcov/mapfile.h"
#include "map_config.hpp"
#include "mission.hpp"
#ifdef COV_HAVE_NAV_PLOT
#include "nav_plot.hpp"
#endif
#include "plan_config.hpp"
#ifdef COV_HAVE_RENDER
namespace cov {
/// mission_png.cpp: Fig. 1 panels, Fig. 9 sequence and the map images.
bool render_mission_pngs(const Mission &m, const MissionConfig &mc, const std::string &dir);
} // namespace cov
#endif
#ifdef COV_HAVE_GIS
namespace cov {
/// tools/covgis/mission_gis.cpp: GeoTIFF, GeoJSON, KML and the plan CSV in DIR/gis/.
bool write_mission_gis(const Mission &m, const MissionConfig &mc, const std::string &dir, bool cog);
} // namespace cov
#endif

#ifndef COV_VERSION
#define COV_VERSION "0.1.0"
#endif

namespace {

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

std::string jnum(double v) {
    if (!std::isfinite(v))
        return "null";
    char b[64];
    std::snprintf(b, sizeof b, "%.6f", v);
    return b;
}

std::string jlist(const std::vector<double> &v) {
    std::string o = "[";
    for (size_t i = 0; i < v.size(); i++)
        o += (i ? ", " : "") + jnum(v[i]);
    return o + "]";
}

std::string jstr(const std::string &s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\')
            o += '\\';
        if (static_cast<unsigned char>(c) < 0x20)
            continue;
        o += c;
    }
    return o + "\"";
}

std::string run_json(const cov::MissionResult &r, const std::string &ind) {
    std::ostringstream o;
    o << ind << "\"planner\": " << jstr(r.planner) << ",\n"
      << ind << "\"stop_rule\": " << jstr(r.stop_rule) << ",\n"
      << ind << "\"seed\": " << r.seed << ",\n"
      << ind << "\"complete\": " << (r.complete ? "true" : "false") << ",\n"
      << ind << "\"end_reason\": " << jstr(r.end_reason) << ",\n"
      << ind << "\"tracks\": " << r.tracks << ",\n"
      << ind << "\"path_length_m\": " << jnum(r.path_length_m) << ",\n"
      << ind << "\"survey_m\": " << jnum(r.survey_m) << ",\n"
      << ind << "\"transit_m\": " << jnum(r.transit_m) << ",\n"
      << ind << "\"ideal_lawnmower_m\": " << jnum(r.ideal_lawnmower_m) << ",\n"
      << ind << "\"efficiency\": " << jnum(r.efficiency) << ",\n"
      << ind << "\"mission_time_s\": " << jnum(r.mission_time_s) << ",\n"
      << ind << "\"wall_time_s\": " << jnum(r.wall_time_s) << ",\n"
      << ind << "\"coverage\": {\"desired\": " << jnum(r.cov_desired)
      << ", \"believed\": " << jnum(r.cov_believed) << ", \"estimated\": " << jnum(r.cov_estimated)
      << ", \"actual\": " << jnum(r.cov_actual) << "},\n"
      << ind << "\"criterion16\": {\"estimated\": " << jnum(r.c16_estimated)
      << ", \"actual\": " << jnum(r.c16_actual) << "},\n"
      << ind << "\"confident_mean_estimated\": " << jnum(r.confident_estimated) << ",\n"
      << ind << "\"max_track_deviation_m\": " << jnum(r.max_track_deviation_m) << ",\n"
      << ind << "\"max_nav_error_m\": " << jnum(r.max_nav_error_m) << ",\n"
      << ind << "\"nav\": " << cov::nav::totals_json(r.nav) << ",\n"
      << ind << "\"planner_ms\": {\"mean\": " << jnum(r.planner_ms_mean)
      << ", \"max\": " << jnum(r.planner_ms_max) << ", \"each\": " << jlist(r.planner_ms_each)
      << "},\n"
      << ind << "\"honesty16\": {\"claimed\": " << jnum(r.claimed16_frac)
      << ", \"overclaimed\": " << jnum(r.overclaim16_frac)
      << ", \"overclaimed_of_claimed\": " << jnum(r.overclaim16_of_claimed)
      << ", \"p_excess_mean\": " << jnum(r.p16_excess_mean) << "},\n";
    const cov::MissionLoss &L = r.loss;
    o << ind << "\"loss\": {\"drop_nav\": " << jnum(L.drop_nav)
      << ", \"drop_tiles\": " << jnum(L.drop_tiles) << ", \"nav_sent\": " << L.nav_sent
      << ", \"nav_dropped\": " << L.nav_dropped << ", \"tiles_sent\": " << L.tiles_sent
      << ", \"tiles_dropped\": " << L.tiles_dropped << ", \"statuses\": " << L.statuses
      << ", \"gaps_detected\": " << L.gaps_detected
      << ", \"tiles_missing_detected\": " << L.tiles_missing_detected
      << ", \"repair_requests\": " << L.repair_requests
      << ", \"requests_dropped\": " << L.requests_dropped
      << ", \"full_requests\": " << L.full_requests
      << ", \"tiles_requested\": " << L.tiles_requested
      << ", \"tiles_repaired\": " << L.tiles_repaired << ", \"tiles_cleared\": " << L.tiles_cleared
      << ", \"repair_publications\": " << L.repair_publications
      << ", \"inexact_after_status\": " << L.inexact_after_status
      << ", \"max_table_bytes\": " << L.max_table_bytes << ", \"decisions\": " << L.decisions
      << ", \"decisions_on_exact_mirror\": " << L.decisions_on_exact_mirror
      << ", \"decisions_mirror_equal_map\": " << L.decisions_mirror_equal_map
      << ", \"decisions_deferred\": " << L.decisions_deferred
      << ", \"final_mirror_exact\": " << (L.final_exact ? "true" : "false")
      << ", \"all_decisions_exact\": "
      << (L.decisions_on_exact_mirror == L.decisions && L.decisions_mirror_equal_map == L.decisions
              ? "true"
              : "false")
      << "}";
    return o.str();
}

// nav_report.json (every fix, every window's NEES) and, with OpenCV, its picture.
bool write_nav_report(const std::string &dir, const cov::Mission &m) {
    std::ofstream js(dir + "/nav_report.json");
    js << m.nav_report().json();
    if (!js) {
        std::fprintf(stderr, "covmission: cannot write %s/nav_report.json\n", dir.c_str());
        return false;
    }
#ifdef COV_HAVE_NAV_PLOT
    std::string err;
    if (!cov::replay::write_nav_plot(dir + "/nav_report.png", m.nav_report(), m.nav_path(), &err)) {
        std::fprintf(stderr, "covmission: %s\n", err.c_str());
        return false;
    }
#endif
    return true;
}

const cov::cli::Program kProgram{
    "covmission",
    COV_VERSION,
    "usage: covmission [options]",
    "Runs closed-loop survey missions: simulated vehicle + navigation (EKF + RTS) +\n"
    "coverage map + track planner, on a virtual clock, deterministic for a seed.",
    "Single run writes: DIR/mission.lcmlog (every channel, lcm-logplayer readable),\n"
    "DIR/map.covmap (estimated), desired/believed/actual.covmap, DIR/summary.json and\n"
    "the PNGs (fig1.png, fig9.png, mean_confidence.png, ...). wall_time_s, planner_ms\n"
    "(mean, max and each decision's, ms) and track_wall_time_s (wall seconds from the\n"
    "start to each track's decision) are wall-clock measurements: they are the only\n"
    "fields that differ between two runs of a seed.\n"
    "summary.json \"loss\": messages dropped, gaps the mirror detected, repair requests,\n"
    "tiles repaired, and whether every decision was taken on an exact mirror;\n"
    "survey_m / transit_m: the true path on legs / the rest; efficiency: path_length_m\n"
    "over ideal_lawnmower_m, the ideal-spacing lawnmower's Dubins path (docs/planning-dubins.md);\n"
    "\"honesty16\": per cell, the share where the estimate claims P(W >= w_thresh) >= p2\n"
    "and the actual map does not.\n"
    "\n"
    "Exit status: 0 done, 1 a mission failed or an output could not be written, 2 bad\n"
    "option or configuration.",
    2,
    0,
    true,
    false};

struct Options {
    std::vector<std::string> planners{"adaptive"};
    std::string stop_rule, seabed, config, out = "out/mission", lawnmower_order;
    unsigned long long seed = 1;
    int runs = 1, jobs = 1;
    double drop_nav = 0, drop_tiles = 0;
    bool log = true, images = true, quiet = false;
    bool gis = false, gis_cog = false;
    std::vector<std::string> log_channels; ///< empty: every channel
};

// The items of a comma list, empty ones included ("a,,b" -> a, "", b).
std::vector<std::string> comma_items(const char *arg) {
    std::vector<std::string> items;
    std::stringstream ss(arg);
    std::string item;
    while (std::getline(ss, item, ','))
        items.push_back(item);
    return items;
}

// --log-channels: a comma list of channel names.
cov::cli::Setter channel_list(std::vector<std::string> *out) {
    return [out](const char *arg) -> std::string {
        *out = comma_items(arg);
        for (const std::string &c : *out)
            if (c.empty())
                return "has an empty channel name";
        return out->empty() ? "names no channel" : "";
    };
}

// --planner: one planner or a comma list, each adaptive | lawnmower | overlap.
cov::cli::Setter planner_list(std::vector<std::string> *out) {
    return [out](const char *arg) -> std::string {
        *out = comma_items(arg);
        for (const std::string &p : *out) {
            cov::PlannerKind k;
            if (!cov::parse_planner(p, &k))
                return p == arg ? "is not adaptive, lawnmower or overlap"
                                : "names '" + p + "', not adaptive, lawnmower or overlap";
        }
        return out->empty() ? "names no planner" : "";
    };
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    auto gis_cog = [o](const char *) {
        o->gis = o->gis_cog = true;
        return std::string();
    };
    return {
        {"planner", 0, "P", "adaptive | lawnmower | overlap, or a comma list (default adaptive)",
         planner_list(&o->planners)},
        {"stop-rule", 0, "R", "expectation (criterion 17) | confident (default from [plan])",
         cli::text(&o->stop_rule)},
        {"lawnmower-order", 0, "O",
         "sequential | interlaced: the lawnmower and overlap baselines'\n"
         "order of legs (default from [plan] lawnmower_order)",
         cli::text(&o->lawnmower_order)},
        {"seed", 0, "N", "first seed (default 1)", cli::integer(&o->seed, 0, 1ULL << 40)},
        {"runs", 0, "N",
         "N seeded missions per planner (default 1); summary.json then\n"
         "holds every run and the aggregates per planner",
         cli::integer(&o->runs, 1, 100000)},
        {"jobs", 0, "N", "missions run in parallel with --runs (default 1)",
         cli::integer(&o->jobs, 1, 64)},
        {"seabed", 0, "X", "seabed curve: cobble-10m | sand-10m | clay-10m (default [map])",
         cli::text(&o->seabed)},
        {"config", 0, "FILE",
         "libcov.toml (default: the repository's daemons/etc/libcov.toml\n"
         "if present, else built-in defaults)",
         cli::text(&o->config)},
        {"out", 0, "DIR", "output folder (default out/mission)", cli::text(&o->out)},
        {"drop-nav", 0, "F",
         "drop the fraction F in [0, 1) of the NAV messages between the\n"
         "navigation core and the estimated map core (default 0)",
         cli::fraction(&o->drop_nav)},
        {"drop-tiles", 0, "F",
         "drop the fraction F in [0, 1) of the COVERAGE_TILE messages and\n"
         "COVERAGE_RESYNC requests between the map core and the planner's\n"
         "mirror (default 0); the mirror repairs tile by tile\n"
         "(losses are drawn from generators seeded by the mission seed)",
         cli::fraction(&o->drop_tiles)},
        {"no-log", 0, "", "do not write the LCM log (single run)", cli::flag(&o->log, false)},
        {"log-channels", 0, "LIST",
         "log only these channels, e.g. NAV,NAV_TRAJECTORY,SONAR,VEHICLE\n"
         "(covmap's inputs: a big survey's COVERAGE_TILE run to GB)",
         channel_list(&o->log_channels)},
        {"no-images", 0, "", "do not render PNGs (single run)", cli::flag(&o->images, false)},
        {"gis", 0, "",
         "also write DIR/gis/: coverage.tif (GeoTIFF, UTM), GeoJSON/KML\n"
         "of the workspace, gaps, legs, paths, GPS fixes, plan.csv\n"
         "(single run; docs/gis.md)",
         cli::flag(&o->gis)},
        {"gis-cog", 0, "", "the same as --gis, COG raster", gis_cog},
        {"quiet", 0, "", "no progress bar", cli::flag(&o->quiet)},
    };
}

cov::MissionConfig load_config(const Options &o) {
    toml::table root;
    std::string path = o.config, dir = ".";
#ifdef COV_SOURCE_CONFIG
    if (path.empty() && access(COV_SOURCE_CONFIG, R_OK) == 0)
        path = COV_SOURCE_CONFIG;
#endif
    if (!path.empty()) {
        root = cov::parse_toml_file(path);
        size_t slash = path.rfind('/');
        if (slash != std::string::npos)
            dir = path.substr(0, slash);
    }
    cov::MissionConfig mc;
    mc.sim = cov::sim::load_sim_config(root);
    cov::nav::NavConfig nc = cov::nav::load_nav_config(root);
    mc.nav = nc.params;
    mc.origin = nc.origin;
    mc.sim.origin = nc.origin;
    cov::MapDaemonConfig md = cov::load_map_config(root, dir);
    mc.map = md.core;
    if (mc.map.workspace_xy_m.empty()) { // the simulator's survey box
        const double x0 = mc.sim.box_x_m, y0 = mc.sim.box_y_m;
        const double x1 = x0 + mc.sim.box_width_m, y1 = y0 + mc.sim.box_height_m;
        mc.map.workspace_xy_m = {x0, y0, x1, y0, x1, y1, x0, y1};
    }
    if (!o.seabed.empty())
        mc.map.default_curve = o.seabed;
    mc.plan = cov::load_plan_config(root, mc.map.workspace_xy_m, mc.map.objective);
    mc.plan.holes_xy_m = mc.map.holes_xy_m;
    mc.plan.survey_heading_rad = cov::survey_heading_rad(mc.map);
    mc.plan.curve = mc.map.default_curve;
    mc.sequencer = cov::load_sequencer_config(root);
    if (!o.stop_rule.empty() && !cov::parse_stop_rule(o.stop_rule, &mc.plan.stop_rule))
        throw cov::ConfigError("--stop-rule '" + o.stop_rule + "' is not expectation or confident");
    if (!o.lawnmower_order.empty() &&
        !cov::parse_lawnmower_order(o.lawnmower_order, &mc.plan.lawnmower_order))
        throw cov::ConfigError("--lawnmower-order '" + o.lawnmower_order +
                               "' is not sequential or interlaced");
    {
        cov::TomlTable t(root, "mission");
        t.number("max_mission_s", &mc.max_mission_s, 60, 7 * 86400);
        t.finish();
    }
    return mc;
}

bool save_map(const std::string &path, const cov_grid_t *g, const cov::MissionConfig &mc) {
    cov_mapfile_meta_t meta{0, -1, mc.origin.lat_deg, mc.origin.lon_deg};
    char err[256] = {0};
    if (cov_mapfile_save(path.c_str(), g, &meta, err, sizeof err) != COV_OK) {
        std::fprintf(stderr, "covmission: %s\n", err);
        return false;
    }
    return true;
}

// The base config of every run: the file, --seabed, --stop-rule and the loss
// fractions; 0, or 2 with the message printed.
int load_base(const Options &o, cov::MissionConfig *base) {
    try {
        *base = load_config(o);
        cov_curve_t *test = nullptr;
        if (cov_curve_preset(base->map.default_curve.c_str(), &test) != COV_OK)
            throw cov::ConfigError("--seabed '" + base->map.default_curve +
                                   "' is not cobble-10m, sand-10m or clay-10m");
        cov::CurvePtr owned(test);
        base->drop_nav = o.drop_nav;
        base->drop_tiles = o.drop_tiles;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covmission: %s\n", e.what());
        return 2;
    }
    return 0;
}

void write_single_summary(const std::string &path, const cov::MissionResult &r) {
    std::ofstream js(path);
    js << "{\n" << run_json(r, "  ") << ",\n  \"tracks_list\": [\n";
    for (size_t i = 0; i < r.track_list.size(); i++) {
        const auto &t = r.track_list[i];
        js << "    {\"id\": " << t.id << ", \"start_m\": [" << jnum(t.start_x_m) << ", "
           << jnum(t.start_y_m) << "], \"end_m\": [" << jnum(t.end_x_m) << ", " << jnum(t.end_y_m)
           << "], \"reason\": " << jstr(t.reason) << "}" << (i + 1 < r.track_list.size() ? "," : "")
           << "\n";
    }
    js << "  ],\n  \"track_wall_time_s\": [";
    for (size_t i = 0; i < r.track_list.size(); i++)
        js << (i ? ", " : "") << jnum(r.track_list[i].wall_s);
    js << "]\n}\n";
}

void print_single(const cov::MissionResult &r, const std::string &out) {
    std::printf("covmission: %s seed %llu: %s after %d tracks; coverage desired %.4f believed "
                "%.4f estimated %.4f actual %.4f; outputs in %s/\n",
                r.planner.c_str(), static_cast<unsigned long long>(r.seed),
                r.complete ? "complete" : "NOT complete", r.tracks, r.cov_desired, r.cov_believed,
                r.cov_estimated, r.cov_actual, out.c_str());
    if (r.loss.drop_nav <= 0 && r.loss.drop_tiles <= 0)
        return;
    const cov::MissionLoss &L = r.loss;
    std::printf("covmission: loss: NAV %lld/%lld dropped, tiles %lld/%lld dropped, requests "
                "%lld/%lld dropped; mirror: %lld gaps detected, %lld tiles missing, %lld "
                "repaired; decisions %d, on an exact mirror %d (equal to the map %d), "
                "deferred %d\n",
                static_cast<long long>(L.nav_dropped), static_cast<long long>(L.nav_sent),
                static_cast<long long>(L.tiles_dropped), static_cast<long long>(L.tiles_sent),
                static_cast<long long>(L.requests_dropped),
                static_cast<long long>(L.repair_requests), static_cast<long long>(L.gaps_detected),
                static_cast<long long>(L.tiles_missing_detected),
                static_cast<long long>(L.tiles_repaired), L.decisions, L.decisions_on_exact_mirror,
                L.decisions_mirror_equal_map, L.decisions_deferred);
}

// The GeoTIFF / vector files of a single run (or the refusal of a build without GDAL).
bool write_gis(const cov::Mission &m, const cov::MissionConfig &mc, const Options &o) {
    if (!o.gis)
        return true;
#ifdef COV_HAVE_GIS
    return cov::write_mission_gis(m, mc, o.out, o.gis_cog);
#else
    (void)m;
    (void)mc;
    std::fprintf(stderr, "covmission: --gis: this build has no GDAL (COV_WITH_GDAL=OFF)\n");
    return false;
#endif
}

int run_single(const Options &o, const cov::MissionConfig &base) {
    cov::MissionConfig mc = base;
    cov::parse_planner(o.planners[0], &mc.plan.planner);
    mc.sim.seed = o.seed;
    if (o.log)
        mc.log_path = o.out + "/mission.lcmlog";
    mc.log_channels = o.log_channels;
    cov::Mission m(mc);
    m.keep_snapshots(o.images);
    cov::MissionResult r;
    try {
        r = m.run();
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covmission: %s\n", e.what());
        return 1;
    }
    bool ok = save_map(o.out + "/map.covmap", m.estimated(), mc) &&
              save_map(o.out + "/desired.covmap", m.desired(), mc) &&
              save_map(o.out + "/believed.covmap", m.believed(), mc) &&
              save_map(o.out + "/actual.covmap", m.actual(), mc);
    ok = write_nav_report(o.out, m) && ok;
    write_single_summary(o.out + "/summary.json", r);
#ifdef COV_HAVE_RENDER
    if (o.images)
        ok = cov::render_mission_pngs(m, mc, o.out) && ok;
#endif
    ok = write_gis(m, mc, o) && ok;
    print_single(r, o.out);
    return ok ? 0 : 1;
}

struct Job {
    std::string planner;
    uint64_t seed;
    cov::MissionResult r;
    std::string error;
};

// Runs every job on o.jobs threads, with a progress bar on a terminal.
void run_jobs(const cov::MissionConfig &base, std::vector<Job> *jobs, int threads, bool tty) {
    std::mutex mu;
    size_t next = 0, finished = 0;
    auto worker = [&]() {
        while (true) {
            size_t i;
            {
                std::lock_guard<std::mutex> l(mu);
                if (next >= jobs->size())
                    return;
                i = next++;
            }
            Job &job = (*jobs)[i];
            cov::MissionConfig mc = base;
            cov::parse_planner(job.planner, &mc.plan.planner);
            mc.sim.seed = job.seed;
            try {
                cov::Mission m(mc);
                job.r = m.run();
            } catch (const std::exception &e) {
                job.error = e.what();
            }
            std::lock_guard<std::mutex> l(mu);
            finished++;
            if (tty) {
                const int w = 40, filled = static_cast<int>(w * finished / jobs->size());
                std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu missions", filled,
                             "########################################", w - filled, "", finished,
                             jobs->size());
            }
        }
    };
    std::vector<std::thread> th;
    for (int j = 0; j < threads; j++)
        th.emplace_back(worker);
    for (auto &t : th)
        t.join();
    if (tty)
        std::fprintf(stderr, "\n");
}

// One planner's aggregates over its runs.
struct Aggregate {
    double n = 0, succ = 0, honest = 0, tracks = 0, len = 0, est = 0, act = 0, complete = 0;
    double pm = 0, pmax = 0, actual_min = 1, exact_runs = 0, gaps = 0, repaired = 0;
    double surf = 0, surf_in = 0, nis_sum = 0, win = 0, win_in = 0, nees_sum = 0, resets = 0;
    double over_max = -1;
    double survey = 0, transit = 0, eff = 0, eff_max = 0;

    void add(const cov::MissionResult &r, double w_avg) {
        n++;
        succ += r.cov_actual >= w_avg;
        honest += r.cov_estimated <= r.cov_actual + 0.005;
        tracks += r.tracks;
        len += r.path_length_m;
        survey += r.survey_m;
        transit += r.transit_m;
        eff += r.efficiency;
        eff_max = std::max(eff_max, r.efficiency);
        est += r.cov_estimated;
        act += r.cov_actual;
        complete += r.complete;
        pm += r.planner_ms_mean;
        pmax = std::max(pmax, r.planner_ms_max);
        actual_min = std::min(actual_min, r.cov_actual);
        const cov::MissionLoss &L = r.loss;
        exact_runs += L.decisions_on_exact_mirror == L.decisions &&
                      L.decisions_mirror_equal_map == L.decisions;
        gaps += static_cast<double>(L.gaps_detected);
        repaired += static_cast<double>(L.tiles_repaired);
        const cov::nav::NavReportTotals &N = r.nav;
        surf += static_cast<double>(N.surfacings);
        surf_in += static_cast<double>(N.surfacings_in_band);
        nis_sum += N.mean_surfacing_nis * static_cast<double>(N.surfacings);
        win += static_cast<double>(N.windows);
        win_in += static_cast<double>(N.windows_in_band);
        nees_sum += N.mean_window_nees * static_cast<double>(N.windows);
        resets += static_cast<double>(N.resets);
        over_max = std::max(over_max, r.cov_estimated - r.cov_actual);
    }
    double nis_mean() const { return surf > 0 ? nis_sum / surf : 0; }
    double nis_in() const { return surf > 0 ? surf_in / surf : 0; }
    double nees_mean() const { return win > 0 ? nees_sum / win : 0; }
    double nees_in() const { return win > 0 ? win_in / win : 0; }
};

std::string aggregate_json(const Aggregate &a) {
    std::ostringstream js;
    const double n = a.n;
    js << "{\"runs\": " << n << ", \"success_rate\": " << jnum(a.succ / n)
       << ", \"honest_rate\": " << jnum(a.honest / n)
       << ", \"complete_rate\": " << jnum(a.complete / n)
       << ", \"mean_tracks\": " << jnum(a.tracks / n)
       << ", \"mean_path_length_m\": " << jnum(a.len / n)
       << ", \"mean_survey_m\": " << jnum(a.survey / n)
       << ", \"mean_transit_m\": " << jnum(a.transit / n)
       << ", \"mean_efficiency\": " << jnum(a.eff / n)
       << ", \"max_efficiency\": " << jnum(a.eff_max) << ", \"mean_estimated\": " << jnum(a.est / n)
       << ", \"mean_actual\": " << jnum(a.act / n) << ", \"min_actual\": " << jnum(a.actual_min)
       << ", \"planner_ms_mean\": " << jnum(a.pm / n) << ", \"planner_ms_max\": " << jnum(a.pmax)
       << ", \"runs_all_decisions_exact\": " << a.exact_runs
       << ", \"mean_gaps_detected\": " << jnum(a.gaps / n)
       << ", \"mean_tiles_repaired\": " << jnum(a.repaired / n)
       << ", \"nav\": {\"surfacings\": " << a.surf
       << ", \"mean_surfacing_nis\": " << jnum(a.nis_mean())
       << ", \"surfacings_in_band\": " << jnum(a.nis_in()) << ", \"windows\": " << a.win
       << ", \"mean_window_nees\": " << jnum(a.nees_mean())
       << ", \"windows_in_band\": " << jnum(a.nees_in()) << ", \"resets\": " << a.resets
       << ", \"max_estimated_minus_actual\": " << jnum(a.over_max) << "}}";
    return js.str();
}

void print_aggregate(const std::string &p, const Aggregate &a) {
    const double n = a.n;
    std::printf("%-10s runs %3.0f  success %.2f  honest %.2f  tracks %.1f  path %.0f m  "
                "estimated %.4f  actual %.4f (min %.4f)  exact decisions %.0f/%.0f runs\n",
                p.c_str(), n, a.succ / n, a.honest / n, a.tracks / n, a.len / n, a.est / n,
                a.act / n, a.actual_min, a.exact_runs, n);
    std::printf("%-10s nav: %.0f surfacings, mean NIS %.2f, %.1f %% in the 95 %% band; "
                "window NEES mean %.2f, %.1f %% in band; %.0f resets; max est-act %+.4f\n",
                p.c_str(), a.surf, a.nis_mean(), 100 * a.nis_in(), a.nees_mean(), 100 * a.nees_in(),
                a.resets, a.over_max);
    std::printf("%-10s path: survey %.0f m, transit %.0f m; efficiency (path / ideal "
                "lawnmower) mean %.3f, max %.3f\n",
                p.c_str(), a.survey / n, a.transit / n, a.eff / n, a.eff_max);
}

void write_many_summary(const Options &o, const std::vector<Job> &jobs, double w_avg) {
    std::ofstream js(o.out + "/summary.json");
    js << "{\n  \"runs\": [\n";
    for (size_t i = 0; i < jobs.size(); i++)
        js << "    {\n"
           << run_json(jobs[i].r, "      ") << "\n    }" << (i + 1 < jobs.size() ? "," : "")
           << "\n";
    js << "  ],\n  \"aggregates\": {\n";
    for (size_t pi = 0; pi < o.planners.size(); pi++) {
        const std::string &p = o.planners[pi];
        Aggregate a;
        for (const auto &j : jobs)
            if (j.planner == p)
                a.add(j.r, w_avg);
        js << "    " << jstr(p) << ": " << aggregate_json(a)
           << (pi + 1 < o.planners.size() ? "," : "") << "\n";
        print_aggregate(p, a);
    }
    js << "  }\n}\n";
}

int run_many(const Options &o, const cov::MissionConfig &base) {
    std::vector<Job> jobs;
    for (const auto &p : o.planners)
        for (int i = 0; i < o.runs; i++)
            jobs.push_back({p, o.seed + static_cast<uint64_t>(i), {}, ""});
    run_jobs(base, &jobs, o.jobs, !o.quiet && isatty(STDERR_FILENO));
    for (const auto &j : jobs)
        if (!j.error.empty()) {
            std::fprintf(stderr, "covmission: %s seed %llu: %s\n", j.planner.c_str(),
                         static_cast<unsigned long long>(j.seed), j.error.c_str());
            return 1;
        }
    write_many_summary(o, jobs, base.map.objective.w_avg);
    std::printf("covmission: summary in %s/summary.json\n", o.out.c_str());
    return 0;
}

} // namespace

int main(int argc, char **argv) {
    cov::keep_freed_heap();
    Options o;
    const cov::cli::Parsed args = cov::cli::parse(kProgram, option_table(&o), argc, argv);
    if (args.exit)
        return args.code;
    cov::MissionConfig base;
    if (const int rc = load_base(o, &base))
        return rc;
    if (!mkdirs(o.out)) {
        std::fprintf(stderr, "covmission: cannot create --out '%s': %s\n", o.out.c_str(),
                     std::strerror(errno));
        return 1;
    }
    if (o.runs == 1 && o.planners.size() == 1)
        return run_single(o, base);
    return run_many(o, base);
}
