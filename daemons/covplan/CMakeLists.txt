# covplan: the track planner (core library + config + LCM daemon).
add_library(cov_plan STATIC plan_core.cpp)
target_include_directories(cov_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cov_plan PUBLIC cov::core)
add_library(cov::plan ALIAS cov_plan)

add_library(cov_plan_config STATIC plan_config.cpp)
target_link_libraries(cov_plan_config PUBLIC cov_plan cov_daemon_common)
