# libcov unit tests: one executable per source file of libcov/src, each
# GoogleTest case its own CTest entry (discovered before the test runs).
set(_libcov_tests curve hist look look_table grid tile_store pass polygon legs criteria criteria_cache info)

foreach(name ${_libcov_tests})
  add_executable(test_libcov_${name} test_${name}.cpp)
  target_include_directories(test_libcov_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_libcov_${name} PRIVATE
    COV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    $<$<BOOL:${COV_SANITIZE}>:COV_TEST_SANITIZE>)
  target_link_libraries(test_libcov_${name} PRIVATE cov::core GTest::gtest_main)
  gtest_discover_tests(test_libcov_${name}
    TEST_PREFIX "libcov."
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS libcov)
endforeach()
# the cold-tile tests compress with cov::io's zlib codec
target_link_libraries(test_libcov_tile_store PRIVATE cov::io)
# the pass kernel's bounds and fuse, tested through a C probe of its internal headers
target_sources(test_libcov_pass PRIVATE pass_kernel_probe.c)
target_include_directories(test_libcov_pass PRIVATE ${PROJECT_SOURCE_DIR}/libcov/src)
