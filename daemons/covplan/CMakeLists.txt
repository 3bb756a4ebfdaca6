# covplan: the track planner (core library + config + LCM daemon).
add_library(cov_plan STATIC plan_core.cpp plan_types.cpp leg_geometry.cpp leg_clipper.cpp drift_model.cpp
            pass_scorer.cpp transit_cost.cpp planner_factory.cpp planner_adaptive.cpp
            planner_lawnmower.cpp planner_overlap.cpp mission_sequencer.cpp dubins.cpp
            gap_columns.cpp)
target_include_directories(cov_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cov_plan PUBLIC cov::core cov_common_core)
add_library(cov::plan ALIAS cov_plan)

add_library(cov_plan_config STATIC plan_config.cpp)
target_link_libraries(cov_plan_config PUBLIC cov_plan cov_daemon_common)

# The LCM shell (used by the daemon and by the tests over memq://) and the daemon.
if(TARGET cov_map_config)
  add_library(cov_plan_shell STATIC plan_shell.cpp)
  target_include_directories(cov_plan_shell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(cov_plan_shell PUBLIC cov_plan cov::wire cov::io cov::daemon_common
                        cov::lcmtypes_cpp lcm::lcm)

  add_executable(covplan main.cpp)
  target_link_libraries(covplan PRIVATE cov_plan_shell cov_plan_config cov_map_config)
  target_compile_definitions(covplan PRIVATE COV_VERSION="${PROJECT_VERSION}"
    COV_DEFAULT_CONFIG="${CMAKE_INSTALL_FULL_SYSCONFDIR}/libcov/libcov.toml")
  install(TARGETS covplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
