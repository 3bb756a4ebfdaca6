// sim_config.hpp - [origin] and [sim] tables of libcov.toml -> SimParams.
// Unknown keys and out-of-range values throw cov::ConfigError naming "[sim] key".
#ifndef COV_SIM_SIM_CONFIG_HPP
#define COV_SIM_SIM_CONFIG_HPP

#include <toml++/toml.h>

#include "cov/common/geo.hpp"
#include "covsim/sim_core.hpp"

namespace cov {
/** [origin] lat_deg, lon_deg, alt_m (shared by every daemon). */
GeoOrigin load_origin(const toml::table& root);
}  // namespace cov

namespace cov::sim {
/** Read [origin] and [sim]; absent keys keep the SimParams defaults. */
SimParams load_sim_config(const toml::table& root);
}  // namespace cov::sim

#endif  // COV_SIM_SIM_CONFIG_HPP
