# covreplay: deterministic replay of LCM logs through the nav, map and planner
# cores (library cov_replay, reused by the tests) and the command-line tool.
if(NOT TARGET cov_map OR NOT TARGET cov_plan OR NOT TARGET cov_nav OR NOT TARGET cov_nav_shell)
  message(STATUS "covreplay: skipped (needs COV_BUILD_DAEMONS=ON)")
  return()
endif()

add_library(cov_replay STATIC msgdiff.cpp replay.cpp replay_config.cpp)
target_include_directories(cov_replay PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(cov_replay PUBLIC cov_map cov_plan cov_nav cov::wire
                      cov::io cov::lcmtypes_cpp cov_daemon_common
                      PRIVATE cov_plan_config cov_sim_config cov_nav_config)
add_library(cov::replay ALIAS cov_replay)

add_executable(covreplay main.cpp)
target_link_libraries(covreplay PRIVATE cov_replay)
target_compile_definitions(covreplay PRIVATE COV_VERSION="${PROJECT_VERSION}"
  COV_SOURCE_CONFIG="${PROJECT_SOURCE_DIR}/daemons/etc/libcov.toml")
install(TARGETS covreplay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The navigation report's picture (covreplay --nav-report, covmission).
if(TARGET opencv::image)
  add_library(cov_nav_plot STATIC nav_plot.cpp)
  target_include_directories(cov_nav_plot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
  target_link_libraries(cov_nav_plot PUBLIC cov_nav opencv::image)
  target_link_libraries(covreplay PRIVATE cov_nav_plot)
  target_compile_definitions(covreplay PRIVATE COV_HAVE_NAV_PLOT=1)
endif()
