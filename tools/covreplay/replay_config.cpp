// replay_config.cpp - see replay_config.hpp.
#include "replay_config.hpp"

#include "cov/common/toml_table.hpp"
#include "covnav/nav_config.hpp"
#include "covsim/sim_config.hpp"
#include "libcov/handles.hpp"
#include "map_config.hpp"
#include "plan_config.hpp"

namespace cov::replay {

LoadedConfig::~LoadedConfig() {
    free_curves(cfg.curves);
}

void load_replay_config(const std::string &path, const ConfigOverrides &ov, const LogScan &scan,
                        LoadedConfig *out) {
    toml::table root;
    std::string dir = ".";
    if (!path.empty()) {
        root = parse_toml_file(path);
        const size_t slash = path.rfind('/');
        if (slash != std::string::npos)
            dir = path.substr(0, slash);
    }
    out->path = path;
    ReplayConfig &rc = out->cfg;
    const sim::SimParams sim = sim::load_sim_config(root);
    rc.start_x_m = sim.start_x_m;
    rc.start_y_m = sim.start_y_m;
    const nav::NavConfig nc = nav::load_nav_config(root);
    rc.nav = nc.params;
    rc.origin = nc.origin;
    MapDaemonConfig md = load_map_config(root, dir);
    rc.map = md.core;
    if (rc.map.workspace_xy_m.empty()) { // the simulator's survey box, as covmission
        const double x0 = sim.box_x_m, y0 = sim.box_y_m;
        const double x1 = x0 + sim.box_width_m, y1 = y0 + sim.box_height_m;
        rc.map.workspace_xy_m = {x0, y0, x1, y0, x1, y1, x0, y1};
    }
    const std::string seabed = !ov.seabed.empty() ? ov.seabed : scan.seabed;
    if (!seabed.empty())
        rc.map.default_curve = seabed;
    rc.plan = load_plan_config(root, rc.map.workspace_xy_m, rc.map.objective);
    rc.plan.holes_xy_m = rc.map.holes_xy_m;
    rc.plan.survey_heading_rad = survey_heading_rad(rc.map);
    rc.plan.curve = rc.map.default_curve;
    rc.sequencer = load_sequencer_config(root);
    const std::string planner = !ov.planner.empty() ? ov.planner : scan.planner;
    if (!planner.empty() && !parse_planner(planner, &rc.plan.planner))
        throw ConfigError((ov.planner.empty() ? "the log's MISSION planner '" : "--planner '") +
                          planner + "' is not adaptive, lawnmower or overlap");
    const std::string stop = !ov.stop_rule.empty() ? ov.stop_rule : scan.stop_rule;
    if (!stop.empty() && !parse_stop_rule(stop, &rc.plan.stop_rule))
        throw ConfigError(
            (ov.stop_rule.empty() ? "the log's MISSION stop_rule '" : "--stop-rule '") + stop +
            "' is not expectation or confident");
    {
        TomlTable t(root, "mission"); // covmission's table: accepted, not used
        double max_s = 0;
        t.number("max_mission_s", &max_s, 60, 7 * 86400);
        t.finish();
    }
    rc.curves = load_curves(md.curve_files);
    cov_curve_t *test = nullptr;
    if (!rc.curves.count(rc.map.default_curve) &&
        cov_curve_preset(rc.map.default_curve.c_str(), &test) != COV_OK)
        throw ConfigError(
            "seabed '" + rc.map.default_curve +
            "' is not a preset (cobble-10m, sand-10m, clay-10m) or a [map.curves] id");
    const CurvePtr owned(test); // only its existence was asked
}

} // namespace cov::replay
