# covrender tests: rendering library (decoded pixels), world files, log
# reading, and the command line. Each GoogleTest case is its own CTest entry.
if(NOT TARGET covrender)
  return()
endif()

# Example data for the tests' end-to-end runs and the README images.
add_executable(covrender_example_data make_example_data.cpp)
target_link_libraries(covrender_example_data PRIVATE cov::core cov::io cov::lcmtypes_cpp lcm::lcm cov::wire)

add_executable(test_covrender test_render.cpp test_georef.cpp test_logread.cpp test_cli.cpp)
target_include_directories(test_covrender PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/covrender)
target_include_directories(test_covrender SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIR})
target_link_libraries(test_covrender PRIVATE cov_render cov_render_log cov::io ${GeographicLib_LIBRARY}
                      GTest::gtest_main)
target_compile_definitions(test_covrender PRIVATE
  COVRENDER_EXE="$<TARGET_FILE:covrender>"
  COVRENDER_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  $<$<BOOL:${COV_SANITIZE}>:COV_TEST_SANITIZE>)
add_dependencies(test_covrender covrender)
# The multi-track Fig. 9 test renders the log of a short covmission mission of
# test/data/covreplay.toml.
if(TARGET covmission)
  target_compile_definitions(test_covrender PRIVATE
    COVMISSION_EXE="$<TARGET_FILE:covmission>"
    COV_TEST_DATA="${PROJECT_SOURCE_DIR}/test/data")
  add_dependencies(test_covrender covmission)
endif()
gtest_discover_tests(test_covrender
  TEST_PREFIX "covrender."
  DISCOVERY_MODE PRE_TEST
  DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS covrender)
