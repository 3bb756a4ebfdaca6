// nav_convert.hpp - covnav's outputs as LCM messages: NavEstimate -> nav_t,
// Trajectory -> nav_trajectory_t. Shared by covnav's shell and by the tools
// that run the navigation core themselves (covmission, covreplay), so that
// they publish and log the same bytes.
#ifndef COV_WIRE_NAV_CONVERT_HPP
#define COV_WIRE_NAV_CONVERT_HPP

#include <cov/nav_t.hpp>
#include <cov/nav_trajectory_t.hpp>

#include "covnav/nav_core.hpp"

namespace cov::nav {

/** NavEstimate -> nav_t (state and full covariance row-major). Cannot fail. */
cov::nav_t to_nav_msg(const NavEstimate &e);
/** Trajectory -> nav_trajectory_t (t.samples copied). Cannot fail. */
cov::nav_trajectory_t to_trajectory_msg(const Trajectory &t);

} // namespace cov::nav

#endif // COV_WIRE_NAV_CONVERT_HPP
