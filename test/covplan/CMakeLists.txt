# covplan: the planner strategies (constructed maps), and the LCM shell over memq://
# (the planner core's own tests are in test/plan).
if(NOT TARGET cov_plan)
  return()
endif()
add_executable(test_planners test_planners.cpp test_plan_pieces.cpp)
target_link_libraries(test_planners PRIVATE cov_plan cov_plan_config GTest::gtest_main)
gtest_discover_tests(test_planners DISCOVERY_MODE PRE_TEST TEST_PREFIX "covplan.")
add_executable(test_mission_sequencer test_mission_sequencer.cpp)
target_link_libraries(test_mission_sequencer PRIVATE cov_plan cov_plan_config GTest::gtest_main)
gtest_discover_tests(test_mission_sequencer DISCOVERY_MODE PRE_TEST TEST_PREFIX "covplan."
                     DISCOVERY_TIMEOUT 60)

if(NOT TARGET cov_plan_shell)
  return()
endif()
add_executable(test_plan_shell test_plan_shell.cpp)
target_include_directories(test_plan_shell PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../covmap)
target_link_libraries(test_plan_shell PRIVATE cov_plan_shell cov_map GTest::gtest_main)
gtest_discover_tests(test_plan_shell DISCOVERY_MODE PRE_TEST TEST_PREFIX "covplan."
                     DISCOVERY_TIMEOUT 60)
