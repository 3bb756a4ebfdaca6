# covrender: coverage maps to PNGs (OpenCV core + imgproc + imgcodecs).
#
#   cov_render      rendering library: grid + region + overlays -> cv::Mat, world
#                   files (GeographicLib); no I/O. covmission links it too.
#   cov_render_log  reads an LCM event log (tiles -> mirror grid, tracks, paths,
#                   track ends) for covrender and its tests.
#   covrender       the command-line shell.
if(NOT TARGET opencv::image OR NOT TARGET cov::lcmtypes_cpp)
  message(STATUS "covrender: skipped (needs COV_WITH_OPENCV=ON and COV_BUILD_DAEMONS=ON)")
  return()
endif()

find_path(GeographicLib_INCLUDE_DIR NAMES GeographicLib/UTMUPS.hpp)
find_library(GeographicLib_LIBRARY NAMES Geographic GeographicLib)
if(NOT GeographicLib_INCLUDE_DIR OR NOT GeographicLib_LIBRARY)
  message(STATUS "covrender: skipped (GeographicLib not found: apt install libgeographiclib-dev)")
  return()
endif()
mark_as_advanced(GeographicLib_INCLUDE_DIR GeographicLib_LIBRARY)

add_library(cov_render STATIC render.cpp georef.cpp)
target_include_directories(cov_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_include_directories(cov_render SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIR})
target_link_libraries(cov_render PUBLIC cov::core opencv::image PRIVATE ${GeographicLib_LIBRARY})
target_compile_features(cov_render PUBLIC cxx_std_17)
add_library(cov::render ALIAS cov_render)

add_library(cov_render_log STATIC logread.cpp)
target_link_libraries(cov_render_log PUBLIC cov_render cov::lcmtypes_cpp lcm::lcm cov::wire)
add_library(cov::render_log ALIAS cov_render_log)

add_executable(covrender main.cpp)
target_link_libraries(covrender PRIVATE cov_render cov_render_log cov::io cov_gis_workspace
                      cov_daemon_common)
target_compile_definitions(covrender PRIVATE COV_VERSION="${PROJECT_VERSION}")
install(TARGETS covrender RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
