# covmission: the closed-loop mission on a virtual clock (library + tool).
if(NOT TARGET cov_map OR NOT TARGET cov_plan OR NOT TARGET cov_nav OR NOT TARGET cov_sim)
  return()
endif()
add_library(cov_mission STATIC mission.cpp path_report.cpp)
target_include_directories(cov_mission PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cov_mission PUBLIC cov_map cov_plan cov_nav cov::wire cov_sim
                      cov::lcmtypes_cpp lcm::lcm)

add_executable(covmission main.cpp)
target_link_libraries(covmission PRIVATE cov_mission cov_plan_config cov_map cov_sim_config
                      cov_nav_config)
target_compile_definitions(covmission PRIVATE COV_VERSION="${PROJECT_VERSION}"
  COV_SOURCE_CONFIG="${PROJECT_SOURCE_DIR}/daemons/etc/libcov.toml")
if(TARGET cov_render AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mission_png.cpp)
  target_sources(covmission PRIVATE mission_png.cpp)
  target_link_libraries(covmission PRIVATE cov_render)
  target_compile_definitions(covmission PRIVATE COV_HAVE_RENDER=1)
endif()
if(TARGET opencv::image)
  target_link_libraries(covmission PRIVATE cov_nav_plot)
  target_compile_definitions(covmission PRIVATE COV_HAVE_NAV_PLOT=1)
endif()
install(TARGETS covmission RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
