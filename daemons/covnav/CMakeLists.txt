# covnav: estimator core (cov_nav), config loader, LCM shell (cov_nav_shell,
# reused by tests over memq://) and the covnav daemon.
add_library(cov_nav STATIC nav_core.cpp nav_report.cpp nis_monitor.cpp step_window.cpp)
target_include_directories(cov_nav PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
target_link_libraries(cov_nav PUBLIC cov_common_core Eigen3::Eigen)
add_library(cov::nav ALIAS cov_nav)

add_library(cov_nav_config STATIC nav_config.cpp)
target_link_libraries(cov_nav_config PUBLIC cov_nav cov_daemon_common)

add_library(cov_nav_shell STATIC nav_shell.cpp)
target_link_libraries(cov_nav_shell PUBLIC cov_nav cov_daemon_common cov::wire cov::lcmtypes_cpp)

add_executable(covnav main.cpp)
target_link_libraries(covnav PRIVATE cov_nav_shell cov_nav_config)
target_compile_definitions(covnav PRIVATE COV_VERSION="${PROJECT_VERSION}"
  COV_DEFAULT_CONFIG="${CMAKE_INSTALL_FULL_SYSCONFDIR}/libcov/libcov.toml")
install(TARGETS covnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Sanitizer Debug builds: cov_nav at -O1 (what the ASan manual recommends): the
# Eigen-heavy navigation scenarios run ~10x faster than at -O0 (the glider
# profile test would otherwise pass ctest's 600 s timeout).
if(COV_SANITIZE)
  target_compile_options(cov_nav PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
