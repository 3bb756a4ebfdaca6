// plan_config.hpp - the [plan] table of libcov.toml -> PlanConfig.
#ifndef COV_COVPLAN_PLAN_CONFIG_HPP
#define COV_COVPLAN_PLAN_CONFIG_HPP

#include <toml++/toml.h>

#include "mission_sequencer.hpp"
#include "plan_core.hpp"

namespace cov {

/// Read [plan]. The workspace and objective come from [map] (pass them in);
/// unknown keys or out-of-range values throw cov::ConfigError naming the key.
PlanConfig load_plan_config(const toml::table &root, const std::vector<double> &workspace_xy_m,
                            const cov_objective_t &objective);

/// The decision timing of [plan] (no_window_timeout_s, s), which covplan,
/// covmission and covreplay share. Throws cov::ConfigError naming the key.
SequencerConfig load_sequencer_config(const toml::table &root);

} // namespace cov

#endif
