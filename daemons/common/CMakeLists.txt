# daemons/common: pieces shared by the daemon cores and shells.
#
#   cov_common_core   - plain sample structs, angle helpers, the lat/lon <-> local
#                       frame (GeographicLib). No LCM, no I/O, no clock: cores use it.
#   cov_daemon_common - daemon-shell helpers: signal flag, monotonic clock,
#                       poll() loop on lcm_get_fileno, rate-limited log, strict TOML
#                       table reader (toml++), the LCM event-log reader, the
#                       programs' option table (cli.hpp). The sample <-> LCM
#                       message conversions are in daemons/wire.
find_package(tomlplusplus REQUIRED)
if(NOT TARGET cov::geographiclib)
  find_path(GEOGRAPHICLIB_INCLUDE_DIR NAMES GeographicLib/LocalCartesian.hpp REQUIRED)
  find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
  add_library(cov::geographiclib UNKNOWN IMPORTED GLOBAL)
  set_target_properties(cov::geographiclib PROPERTIES
    IMPORTED_LOCATION "${GEOGRAPHICLIB_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${GEOGRAPHICLIB_INCLUDE_DIR}")
endif()

add_library(cov_common_core STATIC src/geo.cpp)
target_include_directories(cov_common_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cov_common_core PUBLIC cov::geographiclib cov::core)
target_compile_features(cov_common_core PUBLIC cxx_std_17)
add_library(cov::common_core ALIAS cov_common_core)

add_library(cov_daemon_common STATIC src/daemon.cpp src/toml_table.cpp src/lcmlog.cpp
            src/recovery.cpp src/cli.cpp)
target_include_directories(cov_daemon_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cov_daemon_common PUBLIC cov_common_core cov::lcmtypes_cpp lcm::lcm
                      tomlplusplus::tomlplusplus)
add_library(cov::daemon_common ALIAS cov_daemon_common)

# daemons/etc/libcov.toml is installed by cmake/CovInstall.cmake (to /etc/libcov/
# for the /usr prefix and the .deb, else <prefix>/etc/libcov/).
