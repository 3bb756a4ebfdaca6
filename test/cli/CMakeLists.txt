# The programs' option table (daemons/common cli.hpp), parsed in-process.
if(NOT TARGET cov_daemon_common)
  return()
endif()
add_executable(test_cli_table test_cli_table.cpp)
target_link_libraries(test_cli_table PRIVATE cov_daemon_common GTest::gtest_main)
gtest_discover_tests(test_cli_table DISCOVERY_MODE PRE_TEST TEST_PREFIX "cli."
                     DISCOVERY_TIMEOUT 60)
