# covwait: tiny LCM helper for scripts/live.sh: wait for MISSION done, check that
# multicast LCM loops back on this host, print map-file checksums.
if(NOT TARGET cov::lcmtypes_cpp OR NOT TARGET cov_daemon_common)
  return()
endif()
add_executable(covwait main.cpp)
target_link_libraries(covwait PRIVATE cov_daemon_common cov::wire cov::lcmtypes_cpp cov::io cov::core
                      lcm::lcm)
target_compile_definitions(covwait PRIVATE COV_VERSION="${PROJECT_VERSION}")
