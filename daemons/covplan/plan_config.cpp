// plan_config.cpp - see plan_config.hpp.
#include "plan_config.hpp"

#include "cov/common/toml_table.hpp"

namespace cov {
namespace {

// The one reader of the key: load_plan_config() reads it too, so that its
// finish() accepts the table.
SequencerConfig read_sequencer(TomlTable &t) {
    SequencerConfig c;
    double timeout_s = static_cast<double>(c.no_window_timeout_us) / kUsPerS;
    t.number("no_window_timeout_s", &timeout_s, 1, 86400);
    c.no_window_timeout_us = static_cast<int64_t>(timeout_s * kUsPerS + 0.5);
    return c;
}

} // namespace

SequencerConfig load_sequencer_config(const toml::table &root) {
    TomlTable t(root, "plan");
    return read_sequencer(t);
}

PlanConfig load_plan_config(const toml::table &root, const std::vector<double> &workspace_xy_m,
                            const cov_objective_t &objective) {
    PlanConfig c;
    c.workspace_xy_m = workspace_xy_m;
    c.objective = objective;
    TomlTable t(root, "plan");
    std::string planner = planner_name(c.planner), stop = stop_rule_name(c.stop_rule);
    t.string("planner", &planner);
    c.planner = planner_from_name(planner); // ConfigError naming it and the allowed names
    t.string("stop_rule", &stop);
    if (!parse_stop_rule(stop, &c.stop_rule))
        t.error("stop_rule", "'" + stop + "' is not expectation or confident");
    t.number("confidence", &c.confidence, 0.5, 0.9999);
    t.string("curve", &c.curve);
    t.number("run_in_m", &c.run_in_m, 0, 500);
    t.number("sigma0_m", &c.sigma0_m, 0, 100);
    t.number("sigma_growth", &c.sigma_growth, 0, 1);
    t.number("candidate_step_m", &c.candidate_step_m, 0.25, 50);
    t.number("gap_margin", &c.gap_margin, 0, 0.5);
    t.number("gap_min_width_m", &c.gap_min_width_m, 0, 1000);
    int64_t mt = c.max_tracks, rs = c.eval_row_step, sr = c.max_scan_rows;
    t.integer("max_tracks", &mt, 1, 10000);
    t.integer("eval_row_step", &rs, 1, 64);
    t.integer("max_scan_rows", &sr, 0, 1000000);
    c.max_tracks = static_cast<int>(mt);
    c.eval_row_step = static_cast<int>(rs);
    c.max_scan_rows = static_cast<int>(sr);
    t.number("scorer_cache_mb", &c.scorer_cache_mb, 0, 1e6);
    t.number("overlap_drift_m", &c.overlap_drift_m, 0, 1000);
    std::string order = lawnmower_order_name(c.lawnmower_order);
    t.string("lawnmower_order", &order);
    if (!parse_lawnmower_order(order, &c.lawnmower_order))
        t.error("lawnmower_order", "'" + order + "' is not sequential or interlaced");
    t.number("turn_radius_m", &c.turn_radius_m, 0.1, 10000);
    std::string select = select_rule_name(c.select);
    t.string("select", &select);
    if (!parse_select_rule(select, &c.select))
        t.error("select", "'" + select + "' is not per_metre or max_benefit");
    t.boolean("partial_legs", &c.partial_legs);
    (void)read_sequencer(t);
    t.finish();
    return c;
}

} // namespace cov
