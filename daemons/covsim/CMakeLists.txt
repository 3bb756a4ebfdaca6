# covsim: simulator core (cov_sim), its config loader and the covsim daemon.
add_library(cov_sim STATIC sim_core.cpp sim_profiles.cpp)
target_include_directories(cov_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
target_link_libraries(cov_sim PUBLIC cov_common_core)
add_library(cov::sim ALIAS cov_sim)

add_library(cov_sim_config STATIC sim_config.cpp)
target_link_libraries(cov_sim_config PUBLIC cov_sim cov_daemon_common cov::core)

add_executable(covsim main.cpp)
target_link_libraries(covsim PRIVATE cov_sim_config cov_daemon_common cov::wire cov::lcmtypes_cpp)
target_compile_definitions(covsim PRIVATE COV_VERSION="${PROJECT_VERSION}"
  COV_DEFAULT_CONFIG="${CMAKE_INSTALL_FULL_SYSCONFDIR}/libcov/libcov.toml")
install(TARGETS covsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Sanitizer Debug builds: cov_sim at -O1 (what the ASan manual recommends): the
# Eigen-heavy navigation scenarios run ~10x faster than at -O0 (the glider
# profile test would otherwise pass ctest's 600 s timeout).
if(COV_SANITIZE)
  target_compile_options(cov_sim PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
