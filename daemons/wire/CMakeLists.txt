# cov_wire: what crosses the bus, for every publisher and subscriber.
#
#   tile_codec   the COVERAGE_TILE payload and the COVERAGE_STATUS tile table
#   mirror       TileMirror: an exact subscriber-side copy of covmap's map
#   lcm_convert  samples <-> LCM messages, and the array-length pre-check that
#                runs before any generated decode()
#   nav_convert  covnav's outputs (NavEstimate, Trajectory) -> nav_t, nav_trajectory_t
#
# No I/O, no clock and no LCM transport: covplan, covrender and the tools link this
# instead of a daemon.
find_package(ZLIB REQUIRED)
find_package(zstd CONFIG REQUIRED) # libzstd-dev: the COVERAGE_TILE payload (format 2)
add_library(cov_wire STATIC src/tile_codec.cpp src/mirror.cpp src/lcm_convert.cpp
            src/nav_convert.cpp)
target_include_directories(cov_wire PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cov_wire PUBLIC cov::core cov_common_core cov_nav cov::lcmtypes_cpp
                      PRIVATE ZLIB::ZLIB zstd::libzstd_shared)
add_library(cov::wire ALIAS cov_wire)
