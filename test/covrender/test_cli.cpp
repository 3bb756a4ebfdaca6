// test_cli.cpp — the covrender command line: help, bad values (exit 2, the
// message names the value), unreadable input (exit 1), and end-to-end runs on
// map files and a log written here, checked on decoded PNG pixels.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <lcm/eventlog.h>

#include <cov/nav_trajectory_t.hpp>
#include <cov/vehicle_t.hpp>

#include <set>

#include "georef.hpp"
#include "render.hpp"
#include "scenario.hpp"

using namespace cov::render;
using namespace covrender_test;
namespace fs = std::filesystem;

namespace {

struct CliRun {
    int status = -1;
    std::string out, err;
};

std::string slurp(const std::string &p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

std::string dir_for(const std::string &name) {
    const std::string d = std::string(COVRENDER_TMP) + "/" + name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

CliRun covrender(const std::string &args, const std::string &dir) {
    CliRun r;
    const std::string cmd = std::string(COVRENDER_EXE) + " " + args + " >" + dir +
                            "/stdout.txt 2>" + dir + "/stderr.txt";
    const int st = std::system(cmd.c_str());
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = slurp(dir + "/stdout.txt");
    r.err = slurp(dir + "/stderr.txt");
    return r;
}

// The small survey as files in dir.
Scenario write_inputs(const std::string &dir, bool origin = true) {
    Scenario sc(small_config());
    sc.save(dir + "/desired.covmap", sc.desired.get(), origin);
    sc.save(dir + "/believed.covmap", sc.believed.get(), origin);
    sc.save(dir + "/estimated.covmap", sc.estimated.get(), origin);
    sc.save(dir + "/actual.covmap", sc.actual.get(), origin);
    write_log(sc, dir + "/survey.lcmlog");
    return sc;
}

} // namespace

TEST(Cli, HelpDocumentsOptionsUnitsAndTheWorldFileConvention) {
    // WHEN covrender --help runs
    const std::string d = dir_for("cli_help");
    const CliRun r = covrender("--help", d);
    // THEN it exits 0 and documents the options with units and the world file
    EXPECT_EQ(r.status, 0);
    for (const char *s : {"--map FILE", "--log LOG", "--workspace", "local frame metres",
                          "--w-thresh", "PX_PER_CELL", "A D B E C F", "EPSG 326NN", "meridian",
                          "NOT GEOREFERENCED", "exit status"})
        EXPECT_NE(r.out.find(s), std::string::npos) << "missing '" << s << "'";
    const CliRun v = covrender("--version", d);
    EXPECT_EQ(v.status, 0);
    EXPECT_EQ(v.out.rfind("covrender ", 0), 0u) << v.out;
}

TEST(Cli, BadValuesExitTwoWithAMessageNamingTheValue) {
    const std::string d = dir_for("cli_bad");
    struct Case {
        std::string args, must_name;
    };
    const Case cases[] = {
        {"--map x --out o --w-thresh 0.3", "0.3"},
        {"--map x --out o --w-thresh abc", "'abc'"},
        {"--map x --out o --p2 1.5", "1.5"},
        {"--map x --out o --scale 0", "--scale '0'"},
        {"--map x --out o --scale 3x", "'3x'"},
        {"--map x --out o --workspace '1,2;3,4'", "2 vertices"},
        {"--map x --out o --workspace '1,2;3,q;5,6'", "'3,q'"},
        {"--map x --out o --origin-lat-deg 44", "--origin-lon-deg"},
        {"--map x --out o --bogus", "--bogus"},
        {"--map x", "--out"},
        {"--out o", "--map"},
    };
    for (const Case &c : cases) {
        // WHEN covrender runs with a bad value
        const CliRun r = covrender(c.args, d);
        // THEN it exits 2 and stderr names the value
        EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
        EXPECT_NE(r.err.find(c.must_name), std::string::npos) << c.args << ": " << r.err;
    }
}

TEST(Cli, UnreadableMapExitsOneNamingTheFile) {
    const std::string d = dir_for("cli_unreadable");
    std::ofstream(d + "/corrupt.covmap") << "LIBCOVMP but not really a map";
    for (const std::string &f : {std::string("/nonexistent/map.covmap"), d + "/corrupt.covmap"}) {
        const CliRun r = covrender("--map " + f + " --out " + d + "/out", d);
        EXPECT_EQ(r.status, 1) << r.err;
        EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
    }
}

TEST(Cli, EndToEndMapsAndLogGiveEveryImageAndAWorldFile) {
    // GIVEN the small survey's four maps (origin known) and its log
    const std::string d = dir_for("cli_e2e");
    const Scenario sc = write_inputs(d);
    // WHEN covrender renders them at 3 px per cell
    const std::string out = d + "/out";
    const CliRun r =
        covrender("--map " + d + "/estimated.covmap --log " + d + "/survey.lcmlog --desired " + d +
                      "/desired.covmap --believed " + d + "/believed.covmap --actual " + d +
                      "/actual.covmap --workspace '0,0;100,0;100,150;0,150' --scale 3 --out " + out,
                  d);
    ASSERT_EQ(r.status, 0) << r.err;
    // THEN every image exists and decodes
    for (const char *f :
         {"mean_confidence.png", "p_ge_wthresh.png", "criterion16.png", "fig1.png", "paths.png",
          "fig9.png", "track_001.png", "track_005.png", "mean_confidence_geo.png"}) {
        const cv::Mat img = cv::imread(out + "/" + f, cv::IMREAD_COLOR);
        EXPECT_FALSE(img.empty()) << f;
    }
    // AND the georeferenced raster is the grid at 3 px per cell, north up: its
    // decoded pixels are the library's raster
    const cov_grid_config_t &cfg = *cov_grid_config(sc.estimated.get());
    const cv::Mat3b geo = cv::imread(out + "/mean_confidence_geo.png", cv::IMREAD_COLOR);
    ASSERT_EQ(geo.cols, cfg.width_cells * 3);
    ASSERT_EQ(geo.rows, cfg.height_cells * 3);
    MapInput in;
    in.grid = sc.estimated.get();
    const View view = view_of_grid(cfg, 3);
    EXPECT_EQ(cv::norm(geo, render_raster(in, Layer::Mean, view), cv::NORM_INF), 0.0);
    // AND the world file beside it has the library's six numbers for the origin
    const WorldFile w = world_file(view, sc.cfg.origin_lat_deg, sc.cfg.origin_lon_deg);
    EXPECT_EQ(slurp(out + "/mean_confidence_geo.pgw"), w.pgw_text());
    EXPECT_NE(slurp(out + "/mean_confidence_geo.prj").find("UTM_Zone_20N"), std::string::npos);
    EXPECT_NE(slurp(out + "/mean_confidence_geo.txt").find("EPSG:32620"), std::string::npos);
    // AND the summary reports the log and the criteria
    EXPECT_NE(r.out.find("5 track ends"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(17) mean E[W]"), std::string::npos) << r.out;
    // AND the same command gives the same pixels again
    const std::string out2 = d + "/out2";
    const CliRun r2 = covrender(
        "--map " + d + "/estimated.covmap --log " + d + "/survey.lcmlog --desired " + d +
            "/desired.covmap --believed " + d + "/believed.covmap --actual " + d +
            "/actual.covmap --workspace '0,0;100,0;100,150;0,150' --scale 3 --out " + out2,
        d);
    ASSERT_EQ(r2.status, 0) << r2.err;
    for (const char *f : {"fig1.png", "fig9.png", "paths.png", "criterion16.png"}) {
        const cv::Mat a = cv::imread(out + "/" + f), b = cv::imread(out2 + "/" + f);
        ASSERT_EQ(a.size(), b.size()) << f;
        EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << f;
    }
}

TEST(Cli, LogOnlyMapIsRenderedInLocalMetresAndSaysSo) {
    // GIVEN only a log (its tiles carry no lat/lon)
    const std::string d = dir_for("cli_logonly");
    const Scenario sc = write_inputs(d);
    const std::string out = d + "/out";
    // WHEN covrender renders it
    const CliRun r = covrender("--log " + d + "/survey.lcmlog --out " + out + " --quiet", d);
    ASSERT_EQ(r.status, 0) << r.err;
    // THEN the world file is local metres, no .prj, and the sidecar says so
    const View view = view_of_grid(*cov_grid_config(sc.estimated.get()),
                                   auto_px_per_cell(*cov_grid_config(sc.estimated.get()), 800));
    EXPECT_EQ(slurp(out + "/mean_confidence_geo.pgw"), world_file(view, NAN, NAN).pgw_text());
    EXPECT_FALSE(fs::exists(out + "/mean_confidence_geo.prj"));
    EXPECT_NE(slurp(out + "/mean_confidence_geo.txt").find("NOT GEOREFERENCED"), std::string::npos);
    // AND with --origin-lat-deg/--origin-lon-deg it is georeferenced
    const CliRun r2 = covrender("--log " + d + "/survey.lcmlog --out " + out +
                                    " --quiet --origin-lat-deg 44.62 --origin-lon-deg -63.52",
                                d);
    ASSERT_EQ(r2.status, 0) << r2.err;
    EXPECT_TRUE(fs::exists(out + "/mean_confidence_geo.prj"));
}

#ifdef COVMISSION_EXE
namespace {

// What a log says about its tracks: the tracks VEHICLE reports finished, the
// distinct NAV_TRAJECTORY window ids and the publications of them.
struct LogTracks {
    std::set<std::int64_t> finished, windows;
    int publications = 0;
};

LogTracks count_tracks(const std::string &path) {
    LogTracks t;
    lcm_eventlog_t *log = lcm_eventlog_create(path.c_str(), "r");
    if (!log)
        return t;
    while (lcm_eventlog_event_t *ev = lcm_eventlog_read_next_event(log)) {
        const std::string ch(ev->channel, static_cast<size_t>(ev->channellen));
        if (ch == "NAV_TRAJECTORY") {
            cov::nav_trajectory_t m;
            if (m.decode(ev->data, 0, ev->datalen) >= 0) {
                ++t.publications;
                t.windows.insert(m.window_id);
            }
        } else if (ch == "VEHICLE") {
            cov::vehicle_t m;
            if (m.decode(ev->data, 0, ev->datalen) >= 0 &&
                m.event == cov::vehicle_t::EVENT_TRACK_FINISHED)
                t.finished.insert(m.track_id);
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    return t;
}

cv::Mat3b png(const std::string &path) {
    return cv::imread(path, cv::IMREAD_COLOR);
}

} // namespace

TEST(Cli, MultiTrackMissionLogGivesOnePanelPerFinishedTrackAsCovmissionDoes) {
    // GIVEN a 700 s covmission mission of the regression scenario
    // (test/data/covreplay.toml): the vehicle starts surfaced (a window before
    // any track), finishes 5 tracks, and covnav re-publishes each window at
    // every fix of a surfacing. A panel is a finished track: that is what
    // covmission's own fig9.png shows (one snapshot per decision after a track).
    const std::string d = dir_for("cli_multitrack");
    {
        std::ifstream in(COV_TEST_DATA "/covreplay.toml");
        std::ofstream cfg(d + "/mission.toml");
        for (std::string line; std::getline(in, line);)
            cfg << (line.rfind("max_mission_s = ", 0) == 0 ? "max_mission_s = 700" : line) << "\n";
    }
    const std::string mission =
        std::string(COVMISSION_EXE) + " --config " + d +
        "/mission.toml --planner adaptive --seed 1 --quiet --no-images --out " + d + "/mission >" +
        d + "/mission.txt 2>&1";
    ASSERT_EQ(std::system(mission.c_str()), 0) << slurp(d + "/mission.txt");
    const LogTracks lt = count_tracks(d + "/mission/mission.lcmlog");
    ASSERT_GE(lt.finished.size(), 5u);
    ASSERT_GT(lt.windows.size(), lt.finished.size());
    ASSERT_GT(lt.publications, 5 * static_cast<int>(lt.windows.size()));
    // WHEN covrender renders the log
    const std::string out = d + "/out";
    const CliRun r = covrender("--log " + d + "/mission/mission.lcmlog --out " + out, d);
    ASSERT_EQ(r.status, 0) << r.err;
    // THEN there is one track_NNN.png per finished track, and no other
    std::vector<cv::Mat3b> panels;
    for (int n = 1;; ++n) {
        char name[32];
        std::snprintf(name, sizeof name, "/track_%03d.png", n);
        if (!fs::exists(out + name))
            break;
        panels.push_back(png(out + name));
        ASSERT_FALSE(panels.back().empty()) << name;
    }
    size_t files = 0;
    for (const auto &e : fs::directory_iterator(out))
        files += e.path().filename().string().rfind("track_", 0) == 0;
    EXPECT_EQ(files, panels.size());
    EXPECT_EQ(panels.size(), lt.finished.size());
    EXPECT_NE(r.out.find(std::to_string(lt.finished.size()) + " track ends (" +
                         std::to_string(lt.publications) + " NAV_TRAJECTORY)"),
              std::string::npos)
        << r.out;
    // AND fig9.png is those panels, 4 a row, beside the shared colour bar: the
    // size of the library's mosaic of the track_NNN.png images, and the same
    // pixels left of the bar (the bar's place depends on the panels' layout)
    const cv::Mat3b fig9 = png(out + "/fig9.png");
    ASSERT_FALSE(fig9.empty());
    std::vector<Figure> figs;
    for (const cv::Mat3b &p : panels)
        figs.push_back(Figure{p, {}});
    const cv::Mat3b expect = mosaic(figs, 4, true).image;
    ASSERT_EQ(fig9.rows, expect.rows);
    ASSERT_EQ(fig9.cols, expect.cols);
    int panels_w = 0;
    for (size_t i = 0; i < std::min<size_t>(4, panels.size()); ++i)
        panels_w += panels[i].cols;
    const cv::Rect left(0, 0, panels_w, fig9.rows);
    EXPECT_EQ(cv::norm(fig9(left), expect(left), cv::NORM_INF), 0.0);
}
#endif
