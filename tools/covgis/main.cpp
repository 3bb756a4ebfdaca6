// covgis - a coverage map (and optionally a mission log) to GIS files:
// a GeoTIFF of E[W], P(W >= w_thresh) and the criterion-16 mask in the
// origin's UTM zone, and GeoJSON / KML of the workspace, the coverage gaps,
// the planned legs, the paths and the GPS fixes, plus the plan as CSV.
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "cov/common/cli.hpp"
#include "cov/common/toml_table.hpp"
#include "export.hpp"
#include "logtracks.hpp"
#include "map_config.hpp"

#include "libcov/handles.hpp"

extern "C" {
#include "libcov/mapfile.h"
}

#ifndef COV_VERSION
#define COV_VERSION "0.1.0"
#endif

namespace {

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Options {
    std::string map, out, config, log;
    bool cog = false, geotiff = true, vectors = true;
    double lat = std::numeric_limits<double>::quiet_NaN();
    double lon = std::numeric_limits<double>::quiet_NaN();
};

cov::cli::Program program() {
    return {"covgis",
            COV_VERSION,
            "usage: covgis --map FILE --out DIR [options]",
            "Writes a libcov map (and a mission log) as GIS files in WGS 84 / UTM (see "
            "docs/gis.md).",
            "Writes DIR/coverage.tif (band 1 E[W] lower bound, 2 P(W >= w_thresh), 3 criterion\n"
            "(16) 1 = fail 0 = pass; float32, nodata NaN outside the workspace; EPSG 326zz/327zz,\n"
            "rotated geotransform exact at the grid corners), workspace.{geojson,kml},\n"
            "gaps.{geojson,kml} (failing cells merged: area_m2, mean_ew, cells) and with --log\n"
            "planned_legs, estimated_path, true_path, gps_fixes (.geojson, .kml), plan.csv and\n"
            "plan.geojson (columns leg_index, waypoint_index, track_id, lat_deg, lon_deg, x_m,\n"
            "y_m, speed_mps, reason). Exit status 2: bad arguments; 1: a file could not be\n"
            "read or written.",
            2,
            0,
            true,
            false};
}

std::vector<cov::cli::Option> option_table(Options *o) {
    namespace cli = cov::cli;
    return {
        {"map", 0, "FILE", "map file (covmap checkpoint, covmission map.covmap)",
         cli::text(&o->map)},
        {"out", 0, "DIR", "output folder (created)", cli::text(&o->out)},
        {"config", 0, "FILE",
         "libcov.toml: [origin] and the [map] workspace (workspace,\n"
         "workspace_latlon or workspace_file, holes) and objective\n"
         "(w_thresh, p2); default: the whole grid, w_thresh 0.9, p2 0.95",
         cli::text(&o->config)},
        {"log", 0, "FILE",
         "LCM log (covmission's mission.lcmlog): planned legs, NAV and\n"
         "TRUTH paths, GPS fixes",
         cli::text(&o->log)},
        {"cog", 0, "",
         "coverage.tif as a cloud-optimized GeoTIFF (tiled, overviews\n"
         "holding the minimum E[W] / P and the maximum fail mask)",
         cli::flag(&o->cog)},
        {"lat", 0, "DEG", "local origin latitude when the map file has none",
         cli::number(&o->lat, -90.0, 90.0, "degrees")},
        {"lon", 0, "DEG", "local origin longitude when the map file has none",
         cli::number(&o->lon, -180.0, 180.0, "degrees")},
        {"no-geotiff", 0, "", "vectors only", cli::flag(&o->geotiff, false)},
        {"no-vectors", 0, "", "GeoTIFF only", cli::flag(&o->vectors, false)},
    };
}

// The options, then the ones that must come together; -1: run, else the exit status.
int parse_options(int argc, char **argv, Options *o) {
    const cov::cli::Parsed args = cov::cli::parse(program(), option_table(o), argc, argv);
    if (args.exit)
        return args.code;
    if (o->map.empty() || o->out.empty())
        throw UsageError("--map and --out are required (see --help)");
    if (std::isnan(o->lat) != std::isnan(o->lon))
        throw UsageError("give --lat and --lon together");
    return -1;
}

// --config: the objective, the workspace rings and the origin check against the map's.
void apply_config(const std::string &config, cov::gis::ExportInput *in) {
    const toml::table root = cov::parse_toml_file(config);
    const size_t slash = config.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : config.substr(0, slash);
    const cov::MapDaemonConfig md = cov::load_map_config(root, dir);
    in->obj = md.core.objective;
    const double clat = md.core.origin_lat_deg, clon = md.core.origin_lon_deg;
    if (std::isnan(in->origin.lat_deg)) {
        in->origin.lat_deg = clat;
        in->origin.lon_deg = clon;
    } else if (std::fabs(clat - in->origin.lat_deg) > 1e-9 ||
               std::fabs(clon - in->origin.lon_deg) > 1e-9) {
        char b[256];
        std::snprintf(b, sizeof b,
                      "--config '%s': [origin] %.9f, %.9f differs from the map's origin "
                      "%.9f, %.9f: the workspace would be misplaced",
                      config.c_str(), clat, clon, in->origin.lat_deg, in->origin.lon_deg);
        throw UsageError(b);
    }
    if (!md.core.workspace_xy_m.empty()) {
        in->outer = cov::gis::ring_from_flat(md.core.workspace_xy_m);
        for (const auto &h : md.core.holes_xy_m)
            in->holes.push_back(cov::gis::ring_from_flat(h));
    }
}

std::vector<double> flat_xy(const std::vector<cov::gis::XY> &ring) {
    std::vector<double> v;
    for (const auto &p : ring) {
        v.push_back(p.x_m);
        v.push_back(p.y_m);
    }
    return v;
}

// The workspace of in (outer ring and holes) rasterised on grid; null when there is none.
cov::RegionPtr make_region(const cov::gis::ExportInput &in, const cov_grid_t *grid,
                           const std::string &config) {
    if (in.outer.empty())
        return nullptr;
    cov_workspace_t *w = nullptr;
    const std::vector<double> v = flat_xy(in.outer);
    if (cov_workspace_create(v.data(), in.outer.size(), &w) != COV_OK)
        throw UsageError("--config '" + config + "': [map] workspace is not a valid polygon");
    const cov::WorkspacePtr ws(w);
    for (const auto &h : in.holes) {
        const std::vector<double> hv = flat_xy(h);
        if (cov_workspace_add_hole(w, hv.data(), h.size()) != COV_OK)
            throw UsageError("--config '" + config + "': [map] holes: a hole is not valid");
    }
    cov_region_t *r = nullptr;
    const cov_status_t st = cov_region_create(cov_grid_config(grid), ws.get(), &r);
    if (st != COV_OK)
        throw std::runtime_error(std::string("workspace rasterisation failed: ") +
                                 cov_status_str(st));
    cov::RegionPtr region(r);
    if (cov_region_cells(r) == 0)
        throw UsageError("--config '" + config + "': the workspace covers no cell of the map");
    return region;
}

void print_report(const Options &o, const cov::gis::ExportReport &rep,
                  const cov::gis::Tracks &tracks, const cov::gis::LogTracksCounters &lc) {
    std::printf("covgis: EPSG:%d; %zu workspace cells, %zu fail criterion (16) in %zu gap "
                "polygons; geotransform max error %.3g m\n",
                rep.epsg, rep.workspace_cells, rep.failing_cells, rep.gaps,
                rep.geotransform_max_error_m);
    if (!o.log.empty())
        std::printf("covgis: log %s: %zu legs, %zu NAV, %zu TRUTH, %zu GPS fixes (%lld skipped, "
                    "%lld damaged regions)\n",
                    o.log.c_str(), tracks.legs.size(), tracks.estimated.size(), tracks.truth.size(),
                    tracks.gps.size(), (long long)lc.skipped, (long long)lc.problems);
    std::printf("covgis: wrote in %s/:", o.out.c_str());
    for (const auto &f : rep.files)
        std::printf(" %s", f.c_str());
    std::printf("\n");
}

int run(int argc, char **argv) {
    Options o;
    if (const int rc = parse_options(argc, argv, &o); rc >= 0)
        return rc;
    cov_grid_t *graw = nullptr;
    cov_mapfile_meta_t meta{};
    char err[256] = "";
    if (const cov_status_t st = cov_mapfile_load(o.map.c_str(), &graw, &meta, err, sizeof err);
        st != COV_OK)
        throw std::runtime_error("--map '" + o.map + "': " + (err[0] ? err : cov_status_str(st)));
    const cov::GridPtr grid(graw);
    cov::gis::ExportInput in;
    in.grid = grid.get();
    in.origin.lat_deg = meta.origin_lat_deg;
    in.origin.lon_deg = meta.origin_lon_deg;
    if (!o.config.empty())
        apply_config(o.config, &in);
    if (!std::isnan(o.lat)) {
        if (!std::isnan(meta.origin_lat_deg))
            throw UsageError("--lat/--lon: the map file already has its origin");
        in.origin.lat_deg = o.lat;
        in.origin.lon_deg = o.lon;
    }
    if (std::isnan(in.origin.lat_deg))
        throw UsageError("--map '" + o.map +
                         "' has no origin lat/lon: give --config or --lat/--lon");
    const cov::RegionPtr region = make_region(in, grid.get(), o.config);
    in.region = region.get();
    cov::gis::Tracks tracks;
    cov::gis::LogTracksCounters lc;
    if (!o.log.empty()) {
        tracks = cov::gis::read_log_tracks(o.log, &lc);
        in.tracks = &tracks;
    }
    if (mkdir(o.out.c_str(), 0777) != 0 && errno != EEXIST)
        throw std::runtime_error("--out '" + o.out + "': " + std::strerror(errno));
    cov::gis::ExportOptions opt;
    opt.geotiff = o.geotiff;
    opt.vectors = o.vectors;
    opt.tiff.cog = o.cog;
    print_report(o, cov::gis::export_all(o.out, in, opt), tracks, lc);
    return 0;
}

} // namespace

int main(int argc, char **argv) {
    try {
        return run(argc, argv);
    } catch (const UsageError &e) {
        std::fprintf(stderr, "covgis: %s\n", e.what());
        return 2;
    } catch (const cov::ConfigError &e) {
        std::fprintf(stderr, "covgis: %s\n", e.what());
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "covgis: %s\n", e.what());
        return 1;
    }
}
