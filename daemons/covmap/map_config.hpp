// map_config.hpp - the [map] table of libcov.toml -> MapConfig (start-up only).
#ifndef COV_COVMAP_MAP_CONFIG_HPP
#define COV_COVMAP_MAP_CONFIG_HPP

#include <map>
#include <string>

#include <toml++/toml.h>

#include "map_core.hpp"

namespace cov {

struct MapDaemonConfig {
    MapConfig core;
    std::map<std::string, std::string> curve_files;    ///< [map.curves] id -> CSV path
    std::string checkpoint_path = "covmap.checkpoint"; ///< written after every fold
};

/// Read [origin] and [map]; unknown keys or out-of-range values throw
/// cov::ConfigError naming "[map] key". Relative curve paths are resolved
/// against config_dir. The workspace is one of [map] workspace (local metres),
/// workspace_latlon, or workspace_file (a GeoJSON / KML / shapefile polygon
/// with holes in WGS 84 lon/lat, relative to config_dir, read with OGR: see
/// tools/covgis/workspace_file.hpp); workspace_file excludes [map] holes.
/// [map] holes are keep-out rings in local metres, each inside the workspace
/// and apart from the others (errors name the hole and the vertex);
/// survey_heading_deg in [0, 360] fixes the legs' heading (see
/// docs/planning-geometry.md).
MapDaemonConfig load_map_config(const toml::table &root, const std::string &config_dir);

/// The compass heading of the survey legs, rad in [0, 2 pi): [map]
/// survey_heading_deg when given, otherwise the long axis (minimum-width
/// direction, in [0, pi)) of the workspace (covmap's default workspace, the
/// grid, when none is given). Throws ConfigError if the workspace is invalid.
double survey_heading_rad(const MapConfig &m);

/// Load the curves named in curve_files (CSV); throws ConfigError naming the
/// file and line on a bad curve. The caller owns the returned curves.
CurveSet load_curves(const std::map<std::string, std::string> &files);
void free_curves(CurveSet &curves);

} // namespace cov

#endif // COV_COVMAP_MAP_CONFIG_HPP
