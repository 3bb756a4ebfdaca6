if(NOT TARGET cov_plan)
  return()
endif()
add_executable(test_plan_core test_plan_core.cpp)
target_link_libraries(test_plan_core PRIVATE cov_plan GTest::gtest_main)
gtest_discover_tests(test_plan_core TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)

add_executable(test_dubins test_dubins.cpp)
target_link_libraries(test_dubins PRIVATE cov_plan GTest::gtest_main)
gtest_discover_tests(test_dubins TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)

add_executable(test_lawnmower_order test_lawnmower_order.cpp)
target_include_directories(test_lawnmower_order PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../covplan)
target_link_libraries(test_lawnmower_order PRIVATE cov_plan cov_plan_config GTest::gtest_main)
gtest_discover_tests(test_lawnmower_order TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)

# covmission's path report (its reference is the lawnmower's Dubins path)
if(TARGET cov_mission)
  add_executable(test_path_report test_path_report.cpp)
  target_link_libraries(test_path_report PRIVATE cov_mission GTest::gtest_main)
  gtest_discover_tests(test_path_report TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)
endif()

add_executable(test_plan_partial test_plan_partial.cpp)
target_link_libraries(test_plan_partial PRIVATE cov_plan GTest::gtest_main)
gtest_discover_tests(test_plan_partial TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)

add_executable(test_plan_geometry test_plan_geometry.cpp)
target_link_libraries(test_plan_geometry PRIVATE cov_plan GTest::gtest_main)
gtest_discover_tests(test_plan_geometry TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)

add_executable(test_cell_entropies test_cell_entropies.cpp)
target_link_libraries(test_cell_entropies PRIVATE cov_plan GTest::gtest_main)
gtest_discover_tests(test_cell_entropies TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)

add_executable(test_plan_sweep test_plan_sweep.cpp)
target_link_libraries(test_plan_sweep PRIVATE cov_plan GTest::gtest_main)
gtest_discover_tests(test_plan_sweep TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)

add_executable(test_scorer_cache test_scorer_cache.cpp)
target_link_libraries(test_scorer_cache PRIVATE cov_plan GTest::gtest_main)
gtest_discover_tests(test_scorer_cache TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)
