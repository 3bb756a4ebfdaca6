// map_config.cpp - see map_config.hpp.
#include "map_config.hpp"

#include <cmath>

#include "cov/common/geo.hpp"
#include "cov/common/toml_table.hpp"
#include "workspace_file.hpp"

namespace cov {
namespace {

// [[a, b], [a, b], ...] -> flat a0,b0,a1,b1,...
std::vector<double> read_points(TomlTable &t, const char *key, const toml::node *n) {
    std::vector<double> out;
    const toml::array *arr = n ? n->as_array() : nullptr;
    if (!arr)
        t.error(key, "expected an array of [x, y] pairs");
    for (size_t i = 0; i < arr->size(); i++) {
        const toml::array *p = (*arr)[i].as_array();
        if (!p || p->size() != 2)
            t.error(key, "element " + std::to_string(i) + " is not a pair");
        for (size_t j = 0; j < 2; j++) {
            double v;
            if (auto f = (*p)[j].value_exact<double>())
                v = *f;
            else if (auto k = (*p)[j].value_exact<int64_t>())
                v = static_cast<double>(*k);
            else
                t.error(key, "element " + std::to_string(i) + " is not numeric");
            if (!std::isfinite(v))
                t.error(key, "element " + std::to_string(i) + " not finite");
            out.push_back(v);
        }
    }
    if (out.size() < 6)
        t.error(key, "needs at least 3 vertices");
    return out;
}

// [map] workspace_file: a GeoJSON / KML / shapefile polygon in lat/lon
// (relative to the config file's folder), into the local frame.
void read_workspace_file(TomlTable &t, const toml::node &n, const std::string &config_dir,
                         const GeoOrigin &origin, MapConfig *m) {
    auto path = n.value_exact<std::string>();
    if (!path || path->empty())
        t.error("workspace_file", "expected a file name");
    std::string p = *path;
    if (p[0] != '/' && !config_dir.empty())
        p = config_dir + "/" + p;
    try {
        gis::WorkspaceRings r = gis::read_workspace_file(p, origin);
        m->workspace_xy_m = std::move(r.outer_xy_m);
        m->holes_xy_m = std::move(r.holes_xy_m);
    } catch (const std::exception &e) {
        t.error("workspace_file", e.what());
    }
}

} // namespace

MapDaemonConfig load_map_config(const toml::table &root, const std::string &config_dir) {
    MapDaemonConfig c;
    GeoOrigin origin;
    {
        TomlTable o(root, "origin");
        o.number("lat_deg", &origin.lat_deg, -90, 90);
        o.number("lon_deg", &origin.lon_deg, -180, 180);
        o.number("alt_m", &origin.alt_m, -1e4, 1e4);
        o.finish();
    }
    c.core.origin_lat_deg = origin.lat_deg;
    c.core.origin_lon_deg = origin.lon_deg;
    TomlTable t(root, "map");
    MapConfig &m = c.core;
    t.number("grid_origin_x_m", &m.origin_x_m, -1e6, 1e6);
    t.number("grid_origin_y_m", &m.origin_y_m, -1e6, 1e6);
    t.number("width_m", &m.width_m, 1, 1e5);
    t.number("height_m", &m.height_m, 1, 1e5);
    t.number("cell_m", &m.cell_m, 0.05, 100);
    int64_t bins = m.bins;
    t.integer("bins", &bins, COV_K_MIN, COV_K_MAX);
    m.bins = static_cast<int>(bins);
    t.number("w_thresh", &m.objective.w_thresh, 0.5000001, 1);
    t.number("p2", &m.objective.p2, 0, 1);
    t.number("p1", &m.objective.p1, 0, 1);
    t.number("w_avg", &m.objective.w_avg, 0.5, 1);
    t.number("straight_tol_deg", &m.straight_tol_deg, 0.1, 90);
    t.number("max_turn_rate_deg_s", &m.max_turn_rate_deg_s, 0.01, 180);
    t.number("publish_period_s", &m.publish_period_s, 0.01, 3600);
    t.number("max_time_jump_s", &m.max_time_jump_s, 1, 86400);
    t.number("max_position_std_m", &m.max_position_std_m, 1, 1e5);
    t.number("cold_after_s", &m.cold_after_s, 0, 1e7);
    int64_t cold_cache = m.cold_cache_tiles;
    t.integer("cold_cache_tiles", &cold_cache, 0, 65536);
    m.cold_cache_tiles = static_cast<int>(cold_cache);
    t.string("default_curve", &m.default_curve);
    t.string("checkpoint_path", &c.checkpoint_path);
    const toml::node *ws = t.node("workspace");
    const toml::node *wsll = t.node("workspace_latlon");
    const toml::node *wsf = t.node("workspace_file");
    if ((ws ? 1 : 0) + (wsll ? 1 : 0) + (wsf ? 1 : 0) > 1)
        t.error(wsf ? "workspace_file" : "workspace_latlon",
                "give only one of workspace, workspace_latlon and workspace_file");
    if (wsf)
        read_workspace_file(t, *wsf, config_dir, origin, &m);
    if (ws)
        m.workspace_xy_m = read_points(t, "workspace", ws);
    if (wsll) {
        LocalFrame frame(origin);
        std::vector<double> ll = read_points(t, "workspace_latlon", wsll);
        for (size_t i = 0; i < ll.size(); i += 2) {
            double x, y;
            if (!frame.to_local(ll[i], ll[i + 1], &x, &y))
                t.error("workspace_latlon", "vertex " + std::to_string(i / 2) + " not a lat/lon");
            m.workspace_xy_m.push_back(x);
            m.workspace_xy_m.push_back(y);
        }
    }
    if (const toml::node *h = t.node("holes")) {
        if (wsf)
            t.error("holes", "workspace_file carries its own holes; give them there");
        const toml::array *arr = h->as_array();
        if (!arr)
            t.error("holes", "expected an array of polygons");
        for (size_t i = 0; i < arr->size(); i++)
            m.holes_xy_m.push_back(read_points(t, "holes", &(*arr)[i]));
    }
    if (const toml::node *cv = t.node("curves")) {
        const toml::table *ct = cv->as_table();
        if (!ct)
            t.error("curves", "expected a table of id = \"file.csv\"");
        for (const auto &kv : *ct) {
            auto path = kv.second.value_exact<std::string>();
            if (!path)
                t.error("curves", std::string(kv.first.str()) + " is not a file name");
            std::string p = *path;
            if (!p.empty() && p[0] != '/' && !config_dir.empty())
                p = config_dir + "/" + p;
            c.curve_files[std::string(kv.first.str())] = p;
        }
    }
    t.finish();
    return c;
}

CurveSet load_curves(const std::map<std::string, std::string> &files) {
    CurveSet out;
    for (const auto &kv : files) {
        cov_curve_t *c = nullptr;
        cov_parse_error_t err{};
        cov_status_t st = cov_curve_load_csv(kv.second.c_str(), &c, &err);
        if (st != COV_OK) {
            free_curves(out);
            throw ConfigError("config: [map.curves] " + kv.first + ": " + kv.second +
                              (err.line > 0 ? ":" + std::to_string(err.line) : std::string()) +
                              ": " + (err.msg[0] ? err.msg : cov_status_str(st)));
        }
        out[kv.first] = c;
    }
    return out;
}

void free_curves(CurveSet &curves) {
    for (auto &kv : curves)
        cov_curve_destroy(const_cast<cov_curve_t *>(kv.second));
    curves.clear();
}

} // namespace cov
