# Simulator core tests.
if(NOT TARGET cov_sim)
  return()
endif()
add_executable(test_sim test_sim.cpp test_sim_profiles.cpp test_sim_legs.cpp test_sim_faults.cpp)
target_link_libraries(test_sim PRIVATE cov_sim cov_sim_config GTest::gtest_main)
target_compile_definitions(test_sim PRIVATE
  COV_TEST_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/../../daemons/etc/libcov.toml")
gtest_discover_tests(test_sim TEST_PREFIX "sim." DISCOVERY_TIMEOUT 30)
