# gis tests: GeoTIFF / COG rasters, workspace files, gap polygons, vectors and
# the covgis / covmission command lines, all read back through GDAL's API.
if(NOT TARGET covgis OR NOT TARGET cov_render)
  return()
endif()
add_executable(test_gis test_geotiff.cpp test_workspace_file.cpp test_gaps.cpp test_cli.cpp)
target_include_directories(test_gis PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/test/covrender ${PROJECT_SOURCE_DIR}/tools/covrender)
target_link_libraries(test_gis PRIVATE cov_gis cov_map cov_render cov::io cov::wire lcm::lcm
                      GTest::gtest_main)
target_compile_definitions(test_gis PRIVATE
  COVGIS_EXE="$<TARGET_FILE:covgis>"
  COVMISSION_EXE="$<TARGET_FILE:covmission>"
  COVRENDER_EXE="$<TARGET_FILE:covrender>"
  SHORT_TOML="${PROJECT_SOURCE_DIR}/test/mission/short.toml"
  GIS_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(test_gis covgis covmission covrender)
gtest_discover_tests(test_gis
  TEST_PREFIX "gis."
  DISCOVERY_MODE PRE_TEST
  DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS gis)

# The figure of docs/gis.md, drawn from the GeoJSON files covgis writes.
add_executable(gis_example_png gis_example_png.cpp)
target_link_libraries(gis_example_png PRIVATE cov_gis opencv::image)
