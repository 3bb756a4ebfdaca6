if(NOT TARGET cov_plan)
  return()
endif()

# One GoogleTest executable per file, its tests named "plan.<Suite>.<Test>".
function(plan_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  gtest_discover_tests(${name} TEST_PREFIX "plan." DISCOVERY_MODE PRE_TEST)
endfunction()

foreach(t test_plan_core test_dubins test_plan_partial test_plan_geometry test_cell_entropies
          test_plan_sweep test_scorer_cache test_scorer_stride test_gap_columns)
  plan_test(${t} cov_plan)
endforeach()

plan_test(test_lawnmower_order cov_plan cov_plan_config)
target_include_directories(test_lawnmower_order PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../covplan)

# covmission's path report (its reference is the lawnmower's Dubins path)
if(TARGET cov_mission)
  plan_test(test_path_report cov_mission)
endif()
