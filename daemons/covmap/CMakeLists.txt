# covmap: the coverage accumulator (core library + LCM daemon).
# The [map] config loader on its own: covplan reads covmap's workspace and curve
# with it and links nothing else of covmap.
add_library(cov_map_config STATIC map_config.cpp)
target_include_directories(cov_map_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cov_map_config PUBLIC cov::core cov::daemon_common cov::wire)

add_library(cov_map STATIC map_core.cpp map_core_create.cpp map_leg.cpp leg_tracker.cpp window_folder.cpp
            map_publisher.cpp map_shell.cpp)
target_include_directories(cov_map PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cov_map PUBLIC cov::core cov::io cov::lcmtypes_cpp cov::daemon_common
                      cov::wire cov_map_config)
add_library(cov::map ALIAS cov_map)

add_executable(covmap main.cpp)
target_link_libraries(covmap PRIVATE cov_map cov::daemon_common)
target_compile_definitions(covmap PRIVATE COV_VERSION="${PROJECT_VERSION}"
  COV_DEFAULT_CONFIG="${CMAKE_INSTALL_FULL_SYSCONFDIR}/libcov/libcov.toml")
install(TARGETS covmap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
