# covreplay tests: the reader, the comparison, the regression logs of test/data
# against their goldens, damaged logs, and the command line. Each case is its
# own CTest entry (covreplay.<Suite>.<Case>).
if(NOT TARGET cov_replay)
  return()
endif()

add_executable(covreplay_logtool logtool.cpp)
target_link_libraries(covreplay_logtool PRIVATE cov_replay)

add_executable(test_covreplay test_covreplay.cpp)
target_link_libraries(test_covreplay PRIVATE cov_replay GTest::gtest_main)
target_compile_definitions(test_covreplay PRIVATE
  COVREPLAY_EXE="$<TARGET_FILE:covreplay>"
  COV_TEST_DATA="${PROJECT_SOURCE_DIR}/test/data"
  COV_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
add_dependencies(test_covreplay covreplay)
if(TARGET covmission)
  target_compile_definitions(test_covreplay PRIVATE COVMISSION_EXE="$<TARGET_FILE:covmission>")
  add_dependencies(test_covreplay covmission)
endif()
gtest_discover_tests(test_covreplay DISCOVERY_MODE PRE_TEST TEST_PREFIX "covreplay."
                     DISCOVERY_TIMEOUT 60)
