// map_config.cpp - see map_config.hpp.
#include "map_config.hpp"

#include <cmath>

#include "cov/common/geo.hpp"
#include "cov/common/toml_table.hpp"
#include "libcov/handles.hpp"
#include "libcov/legs.h"
#include "workspace_file.hpp"

namespace cov {
namespace {

// One vertex [a, b] of a ring; `where` names it ("vertex 3", "hole 1 vertex 3").
void read_vertex(TomlTable &t, const char *key, const toml::node &n, const std::string &where,
                 std::vector<double> *out) {
    const toml::array *p = n.as_array();
    if (!p || p->size() != 2)
        t.error(key, where + " is not a pair [x, y]");
    for (size_t j = 0; j < 2; j++) {
        double v = 0.0;
        if (auto f = (*p)[j].value_exact<double>())
            v = *f;
        else if (auto k = (*p)[j].value_exact<int64_t>())
            v = static_cast<double>(*k);
        else
            t.error(key, where + " is not numeric");
        if (!std::isfinite(v))
            t.error(key, where + " is not finite");
        out->push_back(v);
    }
}

// [[a, b], [a, b], ...] -> flat a0,b0,a1,b1,...; `ring` prefixes the messages
// ("" for the workspace, "hole 2 " for a hole).
std::vector<double> read_points(TomlTable &t, const char *key, const toml::node *n,
                                const std::string &ring = "") {
    std::vector<double> out;
    const toml::array *arr = n ? n->as_array() : nullptr;
    if (!arr)
        t.error(key, ring + "expected an array of [x, y] pairs");
    for (size_t i = 0; i < arr->size(); i++)
        read_vertex(t, key, (*arr)[i], ring + "vertex " + std::to_string(i), &out);
    if (out.size() < 6)
        t.error(key, ring + "needs at least 3 vertices");
    return out;
}

// The workspace's outer ring: the configured one, or covmap's default (the grid).
std::vector<double> workspace_or_grid(const MapConfig &m) {
    if (!m.workspace_xy_m.empty())
        return m.workspace_xy_m;
    const double x0 = m.origin_x_m, y0 = m.origin_y_m;
    const double x1 = x0 + m.width_m, y1 = y0 + m.height_m;
    return {x0, y0, x1, y0, x1, y1, x0, y1};
}

// [map] holes = [[[x, y], ...], ...]: keep-out rings (local metres), each
// checked against the workspace and the holes before it (cov_workspace_check_hole).
void read_holes(TomlTable &t, const toml::node &h, MapConfig *m) {
    const toml::array *arr = h.as_array();
    if (!arr)
        t.error("holes", "expected an array of polygons [[[x, y], ...], ...]");
    const std::vector<double> outer = workspace_or_grid(*m);
    cov_workspace_t *w = nullptr;
    WorkspacePtr ws; // (an invalid workspace is refused at the core's creation)
    if (cov_workspace_create(outer.data(), outer.size() / 2, &w) == COV_OK)
        ws.reset(w);
    for (size_t i = 0; i < arr->size(); i++) {
        const std::string ring = "hole " + std::to_string(i) + " ";
        std::vector<double> xy = read_points(t, "holes", &(*arr)[i], ring);
        size_t bad = 0;
        const cov_status_t st =
            ws ? cov_workspace_check_hole(ws.get(), xy.data(), xy.size() / 2, &bad) : COV_OK;
        if (st == COV_EINVAL)
            t.error("holes", ring + "has zero area");
        if (st == COV_ERANGE)
            t.error("holes", ring + "vertex " + std::to_string(bad) +
                                 " (or the edge from it to the next) is outside the workspace, "
                                 "inside or across another hole, or the hole encloses one: a "
                                 "hole must lie inside the workspace, apart from the others");
        if (ws && cov_workspace_add_hole(ws.get(), xy.data(), xy.size() / 2) != COV_OK)
            t.error("holes", ring + "cannot be added (more than " +
                                 std::to_string(COV_WORKSPACE_MAX_HOLES) + " holes?)");
        m->holes_xy_m.push_back(std::move(xy));
    }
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

// [map] workspace | workspace_latlon | workspace_file, and holes.
void read_workspace(TomlTable &t, const std::string &config_dir, const GeoOrigin &origin,
                    MapConfig *mp) {
    MapConfig &m = *mp;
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
        read_holes(t, *h, &m);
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
    read_workspace(t, config_dir, origin, &m);
    // NaN (absent): the planner's legs follow the workspace's long axis
    t.number("survey_heading_deg", &m.survey_heading_deg, 0.0, 360.0);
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

double survey_heading_rad(const MapConfig &m) {
    constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
    if (std::isfinite(m.survey_heading_deg))
        return std::fmod(m.survey_heading_deg, 360.0) * kDegToRad;
    const std::vector<double> xy = workspace_or_grid(m);
    cov_workspace_t *w = nullptr;
    if (xy.size() % 2 || cov_workspace_create(xy.data(), xy.size() / 2, &w) != COV_OK)
        throw ConfigError("[map] workspace polygon invalid (needs >= 3 finite vertices, "
                          "non-zero area)");
    WorkspacePtr ws(w);
    double heading = 0.0;
    if (cov_workspace_long_axis(w, &heading, nullptr) != COV_OK)
        throw ConfigError("[map] workspace: no long axis (out of memory)");
    return heading;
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
