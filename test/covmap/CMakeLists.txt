if(NOT TARGET cov_map)
  return()
endif()
foreach(t test_map_core test_mirror test_checkpoint test_map_shell test_lcm_precheck test_checkpoint_disk
        test_leg_tracker test_window_folder test_map_publisher test_map_config test_tile_codec)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE cov_map GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE
    COVMAP_EXE="$<TARGET_FILE:covmap>")
  gtest_discover_tests(${t} DISCOVERY_MODE PRE_TEST TEST_PREFIX "covmap." DISCOVERY_TIMEOUT 60)
endforeach()
add_dependencies(test_checkpoint covmap)
find_package(ZLIB REQUIRED)
target_link_libraries(test_tile_codec PRIVATE ZLIB::ZLIB) # writes format-1 (zlib) tiles
