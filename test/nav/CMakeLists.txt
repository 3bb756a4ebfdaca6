# Navigation estimator tests, driven by the seeded simulator.
if(NOT TARGET cov_nav OR NOT TARGET cov_sim)
  return()
endif()
add_executable(test_nav test_nav_adapt.cpp test_nav_consistency.cpp test_nav_core.cpp test_nav_lcm.cpp
  test_step_window.cpp)
target_link_libraries(test_nav PRIVATE cov_nav cov_nav_shell cov_nav_config cov_sim GTest::gtest_main)
target_compile_definitions(test_nav PRIVATE
  COVNAV_PATH="$<TARGET_FILE:covnav>"
  COV_TEST_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/../../daemons/etc/libcov.toml")
add_dependencies(test_nav covnav)
gtest_discover_tests(test_nav TEST_PREFIX "nav." DISCOVERY_TIMEOUT 30)
# Sanitizer Debug builds: test_nav at -O1 (what the ASan manual recommends): the
# Eigen-heavy navigation scenarios run ~10x faster than at -O0 (the glider
# profile test would otherwise pass ctest's 600 s timeout).
if(COV_SANITIZE)
  target_compile_options(test_nav PRIVATE $<$<CONFIG:Debug>:-O1>)
endif()
