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
target_link_libraries(test_lawnmower_order PRIVATE cov_plan cov_plan_config GTest::gtest_main)
gtest_discover_tests(test_lawnmower_order TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)
