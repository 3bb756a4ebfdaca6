# covimport: real sensor logs (PD0, NMEA, CSV) -> one LCM event log. The
# parsers are a library (cov_import) so that test/import and the fuzz targets
# call them directly.
if(NOT TARGET cov_daemon_common)
  message(STATUS "covimport: skipped (needs COV_BUILD_DAEMONS=ON)")
  return()
endif()
add_library(cov_import STATIC civil_time.cpp import_types.cpp pd0.cpp nmea.cpp csv_import.cpp
            output.cpp)
target_include_directories(cov_import PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(cov_import PUBLIC cov_daemon_common cov::wire cov::lcmtypes_cpp)
add_library(cov::import ALIAS cov_import)

add_executable(covimport main.cpp)
target_link_libraries(covimport PRIVATE cov_import)
target_compile_definitions(covimport PRIVATE COV_VERSION="${PROJECT_VERSION}")
install(TARGETS covimport RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
