// covrender — coverage maps to PNGs a survey operator wants to look at.
//
// The shell: options, file input (map files, LCM logs), file output (PNG,
// world files). The drawing is cov_render (render.hpp, georef.hpp); the log
// reading is cov_render_log (logread.hpp).
//
// Exit status: 0 done; 1 an input could not be read or an output written;
// 2 bad command line (the message names the bad value).
#include <sys/stat.h>

#include <opencv2/imgcodecs.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cov/common/cli.hpp"
#include "georef.hpp"
#include "libcov/handles.hpp"
#include "logread.hpp"
#include "render.hpp"
#include "workspace_file.hpp"

extern "C" {
#include "libcov/criteria.h"
#include "libcov/mapfile.h"
#include "libcov/polygon.h"
}

#ifndef COV_VERSION
#define COV_VERSION "unknown"
#endif

namespace {

using namespace cov::render;

constexpr int kExitUsage = 2;
constexpr int kExitFail = 1;

using cov::RegionPtr;
using cov::WorkspacePtr;

// A command-line problem: exit 2 with the message.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
// An input or output problem: exit 1.
struct RunError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// "x,y;x,y;..." in local metres.
PolylineM parse_ring(const char *opt, const std::string &s) {
    PolylineM ring;
    size_t pos = 0;
    int idx = 0;
    while (pos <= s.size()) {
        size_t semi = s.find(';', pos);
        if (semi == std::string::npos)
            semi = s.size();
        std::string v = s.substr(pos, semi - pos);
        pos = semi + 1;
        ++idx;
        if (v.find_first_not_of(" \t") == std::string::npos) {
            if (semi == s.size())
                break; // trailing ';'
            throw UsageError(std::string(opt) + ": vertex " + std::to_string(idx) +
                             " is empty (want \"x,y;x,y;...\", local metres)");
        }
        const size_t comma = v.find(',');
        char *e1 = nullptr, *e2 = nullptr;
        std::string xs = comma == std::string::npos ? v : v.substr(0, comma);
        std::string ys = comma == std::string::npos ? "" : v.substr(comma + 1);
        const double x = std::strtod(xs.c_str(), &e1);
        const double y = std::strtod(ys.c_str(), &e2);
        auto rest_blank = [](const char *p) {
            return std::string(p).find_first_not_of(" \t") == std::string::npos;
        };
        if (comma == std::string::npos || e1 == xs.c_str() || e2 == ys.c_str() || !rest_blank(e1) ||
            !rest_blank(e2) || !std::isfinite(x) || !std::isfinite(y))
            throw UsageError(std::string(opt) + ": vertex " + std::to_string(idx) + " '" + v +
                             "' is not 'x,y' (local metres, x east, y north)");
        ring.push_back({x, y});
    }
    if (ring.size() < 3)
        throw UsageError(std::string(opt) + ": '" + s + "' has " + std::to_string(ring.size()) +
                         " vertices; a ring needs at least 3 (\"x,y;x,y;x,y\", local metres)");
    return ring;
}

struct Options {
    std::string map, log, out;
    std::string desired, believed, estimated, actual;
    std::string workspace, workspace_file;
    std::vector<std::string> holes;
    cov_objective_t obj{0.9, 0.95, 0.95, 0.985};
    int scale = 0;       // 0 = auto
    int panel_scale = 0; // 0 = auto
    double origin_lat = std::numeric_limits<double>::quiet_NaN();
    double origin_lon = std::numeric_limits<double>::quiet_NaN();
    bool origin_given = false;
    LogChannels channels;
    bool quiet = false;
};

struct LoadedMap {
    GridPtr grid;
    cov_mapfile_meta_t meta{};
};

cov::cli::Program program() {
    return {
        "covrender",
        COV_VERSION,
        "usage: covrender (--map FILE | --log LOG) [options] --out DIR",
        "\n"
        "Renders a libcov coverage map as PNGs: E[W] (mean confidence), P(W >= w_thresh),\n"
        "cells failing criterion (16), Fig. 1 panels, tracks and paths, Fig. 9 per-track panels,\n"
        "and world files so a GIS places the map rasters on the chart.",
        "files written in DIR:\n"
        "  mean_confidence.png     E[W] map (viridis 0.5..1), colour bar, scale bar, workspace\n"
        "  p_ge_wthresh.png        P(W >= w_thresh) (viridis 0..1, P2 marked on the bar)\n"
        "  criterion16.png         grey E[W], workspace cells with P(W >= w_thresh) < P2 in red\n"
        "  *_geo.png + .pgw + .txt the same three rasters alone (at --scale, north up, no "
        "margins)\n"
        "    + .prj (UTM only)     with world file, sidecar note and projection\n"
        "  fig1.png                desired | believed | estimated | actual, whichever are given,\n"
        "                          each titled with its mean confidence over the workspace\n"
        "  paths.png               (--log) grey E[W] with tracks (green), estimated path (red),\n"
        "                          true path (blue)\n"
        "  fig9.png, track_NNN.png (--log with NAV_TRAJECTORY) one panel per finished track\n"
        "                          (VEHICLE track finished, then the smoothed window that reaches\n"
        "                          it; without VEHICLE one per window_id): the map after the "
        "track,\n"
        "                          the track (thick green), the true path so far (blue; the\n"
        "                          estimated path in red if there is no TRUTH)\n"
        "\n"
        "images: north up, equal aspect; pixel (col,row) of a map area has its centre at\n"
        "  x = x0 + (col + 0.5) p, y = y0 + H - (row + 0.5) p (local metres, p metres per pixel).\n"
        "\n"
        "world files (.pgw, six lines A D B E C F): pixel (col,row) centre is at\n"
        "  X = A col + B row + C, Y = D col + E row + F; C, F the centre of the upper-left pixel.\n"
        "  Origin known: X, Y are UTM easting/northing (WGS 84, metres) in the zone of the "
        "origin,\n"
        "  EPSG 326NN (north) / 327NN (south), written in the .prj (ESRI WKT) and the .txt; the\n"
        "  local frame (GeographicLib::LocalCartesian at the origin, height 0) is rotated by the\n"
        "  meridian convergence g and scaled by the UTM point scale k, so A ~ k p cos g,\n"
        "  D ~ B ~ k p sin g, E ~ -k p cos g (exactly: least-squares affine fit of the exact\n"
        "  transform over the raster; residual in the .txt). Origin unknown (NaN): X, Y are local\n"
        "  metres (A = p, B = D = 0, E = -p), no .prj, and the .txt says NOT GEOREFERENCED.\n"
        "\n"
        "exit status: 0 done, 1 an input unreadable or an output unwritable, 2 bad option value.",
        kExitUsage,
        0,
        true,
        false};
}

std::vector<cov::cli::Option> input_options(Options *o) {
    namespace cli = cov::cli;
    LogChannels &ch = o->channels;
    return {
        {"", 0, "", "inputs:", nullptr},
        {"map", 0, "FILE",
         "coverage map file (libcov map file, libcov/mapfile.h); the\n'estimated' map",
         cli::text(&o->map)},
        {"log", 0, "LOG",
         "LCM event log: planned tracks (TRACK), estimated path (NAV),\n"
         "true path (TRUTH) overlaid; COVERAGE_TILE rebuilt into a\n"
         "mirror map, snapshotted at each track end (VEHICLE,\n"
         "NAV_TRAJECTORY) for the Fig. 9 panels; the mirror is the\n"
         "map when --map is not given",
         cli::text(&o->log)},
        {"desired", 0, "FILE", "Fig. 1 panel: map of the planned tracks followed exactly",
         cli::text(&o->desired)},
        {"believed", 0, "FILE", "Fig. 1 panel: map of the filtered path treated as certain",
         cli::text(&o->believed)},
        {"estimated", 0, "FILE", "Fig. 1 panel: the probabilistic map (default: --map)",
         cli::text(&o->estimated)},
        {"actual", 0, "FILE", "Fig. 1 panel: map of looks from the true path",
         cli::text(&o->actual)},
        {"workspace", 0, "\"x,y;x,y;...\"",
         "workspace outer ring, local frame metres (x east, y north),\n"
         ">= 3 vertices (default: the map's full extent)",
         cli::text(&o->workspace)},
        {"hole", 0, "\"x,y;x,y;...\"", "keep-out hole in the workspace, local metres (repeatable)",
         cli::append(&o->holes)},
        {"workspace-file", 0, "FILE",
         "the workspace and its holes from a GeoJSON, KML or shapefile\n"
         "polygon in lat/lon ([map] workspace_file; needs the origin)",
         cli::text(&o->workspace_file)},
        {"origin-lat-deg", 0, "DEG",
         "latitude of the local frame origin, degrees north, |lat| <= 89\n"
         "(default: the map file's; needed for a log-only map to be georeferenced)",
         cli::number(&o->origin_lat, -89.0, 89.0, "degrees north")},
        {"origin-lon-deg", 0, "DEG", "longitude of the local frame origin, degrees east",
         cli::number(&o->origin_lon, -180.0, 360.0, "degrees east")},
        {"channel-tile", 0, "NAME", "channel names in the log (default COVERAGE_TILE)",
         cli::text(&ch.tile)},
        {"channel-track", 0, "NAME", "(default TRACK)", cli::text(&ch.track)},
        {"channel-nav", 0, "NAME", "(default NAV)", cli::text(&ch.nav)},
        {"channel-truth", 0, "NAME", "(default TRUTH)", cli::text(&ch.truth)},
        {"channel-trajectory", 0, "NAME", "(default NAV_TRAJECTORY)", cli::text(&ch.trajectory)},
        {"channel-vehicle", 0, "NAME", "(default VEHICLE)", cli::text(&ch.vehicle)},
    };
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    std::vector<cli::Option> t = input_options(o);
    const std::vector<cli::Option> rest = {
        {"", 0, "", "\nobjective (criteria (16) and (17)):", nullptr},
        {"w-thresh", 0, "W", "(16) coverage level, in (0.5, 1] (default 0.9)",
         cli::number(&o->obj.w_thresh, 0.5, 1.0, "coverage level", true)},
        {"p2", 0, "P", "(16) required P(W >= w_thresh) per cell, [0, 1] (default 0.95)",
         cli::number(&o->obj.p2, 0.0, 1.0, "probability")},
        {"p1", 0, "P", "(16) required fraction of cells, [0, 1] (default 0.95)",
         cli::number(&o->obj.p1, 0.0, 1.0, "fraction of cells")},
        {"w-avg", 0, "W", "(17) required mean E[W], [0.5, 1] (default 0.985)",
         cli::number(&o->obj.w_avg, 0.5, 1.0, "mean coverage")},
        {"", 0, "", "\noutput:", nullptr},
        {"out", 0, "DIR", "output folder (created if missing; files are overwritten)",
         cli::text(&o->out)},
        {"scale", 0, "PX_PER_CELL",
         "pixels per map cell for the single maps, 1..16 (default: the\n"
         "largest giving <= 800 px on the long side, at least 1)",
         cli::integer(&o->scale, 1, 16)},
        {"panel-scale", 0, "PX_PER_CELL",
         "pixels per cell in Fig. 1 / Fig. 9 panels, 1..16\n"
         "(default: <= 360 px on the long side)",
         cli::integer(&o->panel_scale, 1, 16)},
        {"quiet", 0, "", "no summary on stdout", cli::flag(&o->quiet)},
    };
    t.insert(t.end(), rest.begin(), rest.end());
    return t;
}

// The options and how they go together (rings checked before any file is read);
// -1: run, else the exit status. Throws UsageError.
int parse_options(int argc, char **argv, Options *o) {
    const cov::cli::Parsed args = cov::cli::parse(program(), option_table(o), argc, argv);
    if (args.exit)
        return args.code;
    const bool have_lat = !std::isnan(o->origin_lat), have_lon = !std::isnan(o->origin_lon);
    if (have_lat != have_lon)
        throw UsageError("--origin-lat-deg and --origin-lon-deg go together (degrees)");
    o->origin_given = have_lat;
    if (!o->workspace.empty())
        (void)parse_ring("--workspace", o->workspace);
    for (const std::string &h : o->holes)
        (void)parse_ring("--hole", h);
    if (o->out.empty())
        throw UsageError("--out DIR is required (output folder)");
    if (!o->map.empty() && !o->estimated.empty() && o->map != o->estimated)
        throw UsageError("--map '" + o->map + "' and --estimated '" + o->estimated +
                         "' name different files: the estimated map is the map");
    if (o->map.empty())
        o->map = o->estimated;
    if (o->map.empty() && o->log.empty())
        throw UsageError("give --map FILE or --log LOG (see --help)");
    return -1;
}

LoadedMap load_map(const char *what, const std::string &path) {
    LoadedMap m;
    cov_grid_t *g = nullptr;
    char err[256] = "";
    const cov_status_t st = cov_mapfile_load(path.c_str(), &g, &m.meta, err, sizeof err);
    if (st != COV_OK)
        throw RunError(std::string(what) + " '" + path + "': " + cov_status_str(st) +
                       (err[0] ? ": " : "") + err);
    m.grid.reset(g);
    return m;
}

void ensure_dir(const std::string &dir) {
    struct stat sb {};
    if (stat(dir.c_str(), &sb) == 0) {
        if (!S_ISDIR(sb.st_mode))
            throw RunError("--out: '" + dir + "' exists and is not a folder");
        return;
    }
    if (mkdir(dir.c_str(), 0777) != 0)
        throw RunError("--out: cannot create folder '" + dir + "': " + std::strerror(errno));
}

void write_png(const std::string &path, const cv::Mat &img) {
    bool ok = false;
    try {
        ok = cv::imwrite(path, img, {cv::IMWRITE_PNG_COMPRESSION, 9});
    } catch (const cv::Exception &e) {
        throw RunError("cannot write '" + path + "': " + e.what());
    }
    if (!ok)
        throw RunError("cannot write '" + path + "'");
}

void write_text(const std::string &path, const std::string &text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f)
        throw RunError("cannot write '" + path + "': " + std::strerror(errno));
}

// The workspace on one grid's geometry.
RegionPtr make_region(const cov_workspace_t *ws, const cov_grid_t *g) {
    cov_region_t *r = nullptr;
    const cov_status_t st = cov_region_create(cov_grid_config(g), ws, &r);
    if (st != COV_OK)
        throw RunError(std::string("workspace rasterisation failed: ") + cov_status_str(st));
    RegionPtr rp(r);
    if (cov_region_cells(r) == 0)
        throw UsageError(
            "--workspace: no cell centre of the map lies inside the workspace (local metres)");
    return rp;
}

PolylineM ring_of(const std::vector<double> &xy) {
    PolylineM r;
    for (size_t i = 0; i + 1 < xy.size(); i += 2)
        r.push_back({xy[i], xy[i + 1]});
    return r;
}

// --workspace-file: the polygon file through the map's (or the given) origin,
// written back as --workspace / --hole rings so that one path builds the region.
void read_workspace_file(Options *o, double lat_deg, double lon_deg) {
    if (o->workspace_file.empty())
        return;
    if (!o->workspace.empty() || !o->holes.empty())
        throw UsageError("--workspace-file and --workspace / --hole: give one or the other");
    if (!std::isfinite(lat_deg) || !std::isfinite(lon_deg))
        throw UsageError("--workspace-file needs the local origin: a --map file or "
                         "--origin-lat-deg / --origin-lon-deg");
    cov::GeoOrigin origin;
    origin.lat_deg = lat_deg;
    origin.lon_deg = lon_deg;
    origin.alt_m = 0.0;
    cov::gis::WorkspaceRings w;
    try {
        w = cov::gis::read_workspace_file(o->workspace_file, origin);
    } catch (const std::exception &e) {
        throw RunError(std::string("--workspace-file: ") + e.what());
    }
    auto text = [](const PolylineM &r) {
        std::string t;
        char b[64];
        for (const PointM &p : r) {
            std::snprintf(b, sizeof b, "%s%.17g,%.17g", t.empty() ? "" : ";", p.x_m, p.y_m);
            t += b;
        }
        return t;
    };
    o->workspace = text(ring_of(w.outer_xy_m));
    for (const auto &h : w.holes_xy_m)
        o->holes.push_back(text(ring_of(h)));
}

WorkspacePtr make_workspace(const Options &o, const cov_grid_config_t &cfg,
                            std::vector<PolylineM> *rings) {
    PolylineM outer;
    if (!o.workspace.empty()) {
        outer = parse_ring("--workspace", o.workspace);
    } else {
        const double x1 = cfg.origin_x_m + cfg.width_cells * cfg.cell_m;
        const double y1 = cfg.origin_y_m + cfg.height_cells * cfg.cell_m;
        outer = {
            {cfg.origin_x_m, cfg.origin_y_m}, {x1, cfg.origin_y_m}, {x1, y1}, {cfg.origin_x_m, y1}};
    }
    auto flat = [](const PolylineM &r) {
        std::vector<double> v;
        for (const PointM &p : r) {
            v.push_back(p.x_m);
            v.push_back(p.y_m);
        }
        return v;
    };
    cov_workspace_t *ws = nullptr;
    std::vector<double> v = flat(outer);
    if (cov_workspace_create(v.data(), outer.size(), &ws) != COV_OK)
        throw UsageError("--workspace: '" + o.workspace +
                         "' is not a valid polygon (non-zero area, <= " +
                         std::to_string(COV_WORKSPACE_MAX_VERTICES) + " vertices, local metres)");
    WorkspacePtr wp(ws);
    if (!o.workspace.empty())
        rings->push_back(outer);
    for (const std::string &h : o.holes) {
        PolylineM ring = parse_ring("--hole", h);
        std::vector<double> hv = flat(ring);
        if (cov_workspace_add_hole(ws, hv.data(), ring.size()) != COV_OK)
            throw UsageError("--hole: '" + h + "' is not a valid hole (non-zero area, at most " +
                             std::to_string(COV_WORKSPACE_MAX_HOLES) + " holes, local metres)");
        rings->push_back(ring);
    }
    return wp;
}

void write_geo(const std::string &dir, const std::string &stem, const cv::Mat3b &raster,
               const View &view, double lat, double lon, std::vector<std::string> *written) {
    const WorldFile wf = world_file(view, lat, lon);
    write_png(dir + "/" + stem + ".png", raster);
    write_text(dir + "/" + stem + ".pgw", wf.pgw_text());
    write_text(dir + "/" + stem + ".txt", wf.note(lat, lon));
    const std::string prj = wf.prj_wkt();
    if (!prj.empty())
        write_text(dir + "/" + stem + ".prj", prj + "\n");
    written->push_back(stem + ".png (+ .pgw .txt" + std::string(prj.empty() ? "" : " .prj") + ")");
}

// The primary map: --map, or the log's mirror (then with no origin).
LoadedMap primary_map(const Options &o, const LogData &logd) {
    if (!o.map.empty())
        return load_map("--map", o.map);
    if (!logd.mirror)
        throw RunError("--log '" + o.log + "': no coverage tile on channel '" + o.channels.tile +
                       "' and no --map: nothing to render");
    LoadedMap primary;
    cov_grid_t *g = nullptr;
    const cov_status_t st = cov_grid_clone(logd.mirror.get(), &g);
    if (st != COV_OK)
        throw RunError(std::string("cloning the log's map: ") + cov_status_str(st));
    primary.grid.reset(g);
    primary.meta.origin_lat_deg = std::numeric_limits<double>::quiet_NaN();
    primary.meta.origin_lon_deg = std::numeric_limits<double>::quiet_NaN();
    return primary;
}

// The workspace and its outline, shared by every panel.
struct Scene {
    WorkspacePtr ws;
    std::vector<PolylineM> rings;
    cov_objective_t obj{};

    MapInput input(const cov_grid_t *g, const cov_region_t *r) const {
        MapInput mi;
        mi.grid = g;
        mi.region = r;
        mi.outline = rings;
        mi.obj = obj;
        return mi;
    }
};

void write_panel(const std::string &path, const MapInput &in, const PanelSpec &spec,
                 const View &view, std::vector<std::string> *written) {
    write_png(path, render_panel(in, spec, view).image);
    written->push_back(path.substr(path.rfind('/') + 1));
}

// mean_confidence.png, p_ge_wthresh.png, criterion16.png.
void write_map_panels(const std::string &dir, const MapInput &in, const PanelStats &st,
                      const View &view, std::vector<std::string> *written) {
    const cov_objective_t &obj = in.obj;
    char t[256];
    PanelSpec mean;
    mean.layer = Layer::Mean;
    mean.title = "E[W]: mean confidence of correct classification";
    std::snprintf(t, sizeof t, "(17): mean E[W] %s over %zu cells (need > %.4g): %s.  (16): %s",
                  pct(st.crit.mean).c_str(), st.crit.cells, obj.w_avg,
                  st.crit.met17 ? "met" : "NOT met", st.crit.met16 ? "met" : "NOT met");
    mean.subtitle = t;
    write_panel(dir + "/mean_confidence.png", in, mean, view, written);
    PanelSpec pge;
    pge.layer = Layer::PGe;
    std::snprintf(t, sizeof t, "P(W >= %.3g): probability that coverage reaches w_thresh",
                  obj.w_thresh);
    pge.title = t;
    std::snprintf(t, sizeof t, "(16): %s of workspace cells have P >= P2 = %.3g (need > %.3g): %s",
                  pct(st.crit.frac16).c_str(), obj.p2, obj.p1, st.crit.met16 ? "met" : "NOT met");
    pge.subtitle = t;
    write_panel(dir + "/p_ge_wthresh.png", in, pge, view, written);
    PanelSpec c16;
    c16.layer = Layer::Criterion16;
    std::snprintf(t, sizeof t, "Criterion (16): red = workspace cells with P(W >= %.3g) < %.3g",
                  obj.w_thresh, obj.p2);
    c16.title = t;
    std::snprintf(t, sizeof t, "%s of cells fail; (16) needs > %s to pass: %s",
                  pct(1.0 - st.crit.frac16).c_str(), pct(obj.p1).c_str(),
                  st.crit.met16 ? "met" : "NOT met");
    c16.subtitle = t;
    write_panel(dir + "/criterion16.png", in, c16, view, written);
}

// The three bare, georeferenced rasters.
void write_geo_rasters(const std::string &dir, const MapInput &in, const View &view, double lat,
                       double lon, std::vector<std::string> *written) {
    write_geo(dir, "mean_confidence_geo", render_raster(in, Layer::Mean, view), view, lat, lon,
              written);
    write_geo(dir, "p_ge_wthresh_geo", render_raster(in, Layer::PGe, view), view, lat, lon,
              written);
    write_geo(dir, "criterion16_geo", render_raster(in, Layer::Criterion16, view), view, lat, lon,
              written);
}

// fig1.png: desired | believed | estimated | actual, whichever are given.
void write_fig1(const Options &o, const Scene &sc, const MapInput &estimated, const View &pview,
                std::vector<std::string> *written) {
    if (o.desired.empty() && o.believed.empty() && o.actual.empty())
        return;
    std::vector<LoadedMap> keep;
    std::vector<RegionPtr> regions;
    std::vector<NamedMap> maps;
    keep.reserve(4);
    regions.reserve(4);
    auto add = [&](const char *name, const std::string &path, const char *opt) {
        if (path.empty())
            return;
        keep.push_back(load_map(opt, path));
        regions.push_back(make_region(sc.ws.get(), keep.back().grid.get()));
        NamedMap nm;
        nm.name = name;
        nm.map = sc.input(keep.back().grid.get(), regions.back().get());
        maps.push_back(nm);
    };
    add("desired", o.desired, "--desired");
    add("believed", o.believed, "--believed");
    if (!o.map.empty()) {
        NamedMap nm;
        nm.name = "estimated";
        nm.map = estimated;
        maps.push_back(nm);
    }
    add("actual", o.actual, "--actual");
    write_png(o.out + "/fig1.png", render_fig1(maps, pview, nullptr).image);
    written->push_back("fig1.png");
}

// One Fig. 9 panel: the map after track n, the track, the path so far.
Figure fig9_panel(const TrackSnapshot &s, int n, const MapInput &mi, int pscale) {
    Overlays so;
    if (s.has_track)
        so.current.push_back(s.track);
    if (!s.truth.empty())
        so.truth = s.truth;
    else
        so.estimated = s.estimated;
    PanelSpec spec;
    spec.layer = Layer::Mean;
    const PanelStats ps = panel_stats(mi);
    char t[160];
    if (s.has_track)
        std::snprintf(t, sizeof t, "%d: track %lld", n, static_cast<long long>(s.track.id));
    else
        std::snprintf(t, sizeof t, "%d: (no track)", n);
    spec.title = t;
    std::snprintf(t, sizeof t, "E[W] %s, t = %.0f s", pct(ps.crit.mean).c_str(),
                  static_cast<double>(s.utime) * 1e-6);
    spec.subtitle = t;
    spec.overlays = &so;
    spec.colorbar = false;
    spec.scalebar = n == 1;
    spec.legend = n == 1;
    return render_panel(mi, spec, view_of_grid(*cov_grid_config(s.grid.get()), pscale));
}

// fig9.png and track_NNN.png, one panel per finished track.
void write_fig9(const std::string &dir, const LogData &logd, const Scene &sc, int pscale,
                std::vector<std::string> *written) {
    std::vector<Figure> panels;
    int n = 0;
    for (const TrackSnapshot &s : logd.snapshots) {
        ++n;
        if (!s.grid)
            continue;
        const RegionPtr r = make_region(sc.ws.get(), s.grid.get());
        Figure f = fig9_panel(s, n, sc.input(s.grid.get(), r.get()), pscale);
        char name[64];
        std::snprintf(name, sizeof name, "/track_%03d.png", n);
        write_png(dir + name, f.image);
        panels.push_back(std::move(f));
    }
    if (panels.empty())
        return;
    write_png(dir + "/fig9.png", mosaic(panels, 4, true).image);
    written->push_back("fig9.png, track_001.png .. track_" + std::to_string(panels.size()) +
                       ".png");
}

void print_summary(const Options &o, const cov_grid_config_t &cfg, const PanelStats &st, double lat,
                   const LogData *logd, const std::vector<std::string> &written) {
    std::printf("covrender: map %zu x %zu cells of %.3g m; workspace %zu cells\n",
                (size_t)cfg.width_cells, (size_t)cfg.height_cells, cfg.cell_m, st.crit.cells);
    std::printf("  (17) mean E[W] = %.4f (need > %.4g): %s\n", st.crit.mean, o.obj.w_avg,
                st.crit.met17 ? "met" : "NOT met");
    std::printf("  (16) fraction with P(W >= %.3g) >= %.3g = %.4f (need > %.3g): %s\n",
                o.obj.w_thresh, o.obj.p2, st.crit.frac16, o.obj.p1,
                st.crit.met16 ? "met" : "NOT met");
    if (std::isnan(lat))
        std::printf("  origin lat/lon unknown: world files in local metres (see *_geo.txt)\n");
    if (logd) {
        const LogCounters &k = logd->counters;
        std::printf(
            "  log: %lld events, %lld tiles applied, %lld rejected, %lld missing (seq gaps), "
            "%lld undecodable, %lld invalid; %zu tracks, %zu NAV, %zu TRUTH, %zu track ends "
            "(%lld NAV_TRAJECTORY)\n",
            (long long)k.events, (long long)k.tiles_applied, (long long)k.tiles_rejected,
            (long long)k.tile_seq_gaps, (long long)k.decode_failures, (long long)k.invalid,
            logd->tracks.size(), logd->estimated.size(), logd->truth.size(), logd->snapshots.size(),
            (long long)k.trajectories);
    }
    std::printf("  wrote in %s:\n", o.out.c_str());
    for (const std::string &w : written)
        std::printf("    %s\n", w.c_str());
}

// paths.png: the planned tracks and both paths over grey E[W].
void write_paths(const std::string &dir, const LogData &logd, const MapInput &in, const View &view,
                 std::vector<std::string> *written) {
    Overlays ov;
    ov.planned = logd.tracks;
    ov.estimated = logd.estimated;
    ov.truth = logd.truth;
    if (ov.empty())
        return;
    PanelSpec spec;
    spec.layer = Layer::Grey;
    spec.title = "Planned tracks, estimated path and true path";
    spec.subtitle = std::string("over E[W] (darker = higher confidence); ") +
                    std::to_string(ov.planned.size()) + " tracks";
    spec.overlays = &ov;
    write_panel(dir + "/paths.png", in, spec, view, written);
}

int run(int argc, char **argv) {
    Options o;
    if (const int rc = parse_options(argc, argv, &o); rc >= 0)
        return rc;
    LogData logd;
    const bool have_log = !o.log.empty();
    std::string err;
    if (have_log && !read_log(o.log, o.channels, &logd, &err))
        throw RunError("--log: " + err);
    const LoadedMap primary = primary_map(o, logd);
    const double lat = o.origin_given ? o.origin_lat : primary.meta.origin_lat_deg;
    const double lon = o.origin_given ? o.origin_lon : primary.meta.origin_lon_deg;
    const cov_grid_config_t &cfg = *cov_grid_config(primary.grid.get());
    read_workspace_file(&o, lat, lon);
    Scene sc;
    sc.obj = o.obj;
    sc.ws = make_workspace(o, cfg, &sc.rings);
    const RegionPtr region = make_region(sc.ws.get(), primary.grid.get());
    ensure_dir(o.out);
    std::vector<std::string> written;
    const MapInput in = sc.input(primary.grid.get(), region.get());
    const View view = view_of_grid(cfg, o.scale ? o.scale : auto_px_per_cell(cfg, 800));
    const PanelStats st = panel_stats(in);
    write_map_panels(o.out, in, st, view, &written);
    write_geo_rasters(o.out, in, view, lat, lon, &written);
    const int pscale = o.panel_scale ? o.panel_scale : auto_px_per_cell(cfg, 360);
    write_fig1(o, sc, in, view_of_grid(cfg, pscale), &written);
    if (have_log) {
        write_paths(o.out, logd, in, view, &written);
        write_fig9(o.out, logd, sc, pscale, &written);
    }
    if (!o.quiet)
        print_summary(o, cfg, st, lat, have_log ? &logd : nullptr, written);
    return 0;
}

} // namespace

int main(int argc, char **argv) {
    try {
        return run(argc, argv);
    } catch (const UsageError &e) {
        std::fprintf(stderr, "covrender: %s\n", e.what());
        return kExitUsage;
    } catch (const RunError &e) {
        std::fprintf(stderr, "covrender: %s\n", e.what());
        return kExitFail;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covrender: %s\n", e.what());
        return kExitFail;
    }
}
