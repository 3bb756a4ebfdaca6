# covgis: GIS in and out with GDAL / OGR (Debian libgdal-dev).
#
#   cov_gis_workspace  [map] workspace_file: a polygon file -> local rings.
#                      Linked into cov_map_config (daemons/covmap's config loader), so
#                      every program reading [map] accepts workspace_file.
#                      Without GDAL (COV_WITH_GDAL=OFF) a stub refuses the key.
#   cov_gis            GeoTIFF / COG rasters, GeoJSON / KML / CSV vectors, the
#                      vector side of an LCM log. covmission links it (--gis).
#   covgis             the command-line tool.
if(NOT TARGET cov_map)
  return()
endif()
option(COV_WITH_GDAL "GIS files (covgis, covmission --gis, [map] workspace_file; needs GDAL)" ON)
if(COV_WITH_GDAL)
  find_package(GDAL CONFIG QUIET)
  if(NOT TARGET GDAL::GDAL)
    find_package(GDAL MODULE)
  endif()
  if(NOT TARGET GDAL::GDAL)
    message(FATAL_ERROR "covgis: GDAL not found (bash scripts/deps.sh, or apt install "
                        "libgdal-dev; or configure with -DCOV_WITH_GDAL=OFF)")
  endif()
endif()

if(NOT COV_WITH_GDAL)
  add_library(cov_gis_workspace STATIC workspace_file_none.cpp)
  target_include_directories(cov_gis_workspace PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(cov_gis_workspace PUBLIC cov_common_core)
  target_link_libraries(cov_map_config PUBLIC cov_gis_workspace)
  message(STATUS "covgis: skipped (COV_WITH_GDAL=OFF); [map] workspace_file is refused")
  return()
endif()

add_library(cov_gis_workspace STATIC workspace_file.cpp gdal_util.cpp)
target_include_directories(cov_gis_workspace PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cov_gis_workspace PUBLIC cov_common_core GDAL::GDAL)
target_link_libraries(cov_map_config PUBLIC cov_gis_workspace)

add_library(cov_gis STATIC utm_frame.cpp layers.cpp geotiff.cpp vectors.cpp logtracks.cpp
            export.cpp)
target_link_libraries(cov_gis PUBLIC cov_gis_workspace cov::core cov::daemon_common cov::wire
                      cov::lcmtypes_cpp GDAL::GDAL)
add_library(cov::gis ALIAS cov_gis)

add_executable(covgis main.cpp)
target_link_libraries(covgis PRIVATE cov_gis cov_map)
target_compile_definitions(covgis PRIVATE COV_VERSION="${PROJECT_VERSION}")
install(TARGETS covgis RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# covmission --gis: its hook lives here so tools/covmission stays untouched
# but for one option and one call in main.cpp.
if(TARGET covmission)
  target_sources(covmission PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mission_gis.cpp)
  target_link_libraries(covmission PRIVATE cov_gis)
  target_compile_definitions(covmission PRIVATE COV_HAVE_GIS=1)
endif()
