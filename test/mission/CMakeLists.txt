# covmission: short closed-loop missions in CTest, their determinism, and the
# mission under 30 % message loss (per-tile repair of the planner's mirror).
if(NOT TARGET covmission)
  return()
endif()
add_test(NAME mission.short_mission_completes_and_is_deterministic
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh $<TARGET_FILE:covmission>
                 ${CMAKE_CURRENT_SOURCE_DIR}/short.toml ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME mission.lossy_30pct_nav_and_tiles_completes_conservative_and_exact
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_lossy.sh $<TARGET_FILE:covmission>
                 ${CMAKE_CURRENT_SOURCE_DIR}/short.toml ${CMAKE_CURRENT_BINARY_DIR}/work-lossy)
add_test(NAME mission.l_shape_with_a_hole_completes_honestly_inside_the_polygon
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_l_shape.sh $<TARGET_FILE:covmission>
                 ${CMAKE_CURRENT_SOURCE_DIR}/short.toml ${CMAKE_CURRENT_BINARY_DIR}/work-l-shape)
add_test(NAME mission.cold_tiles_change_no_map_byte_and_no_decision
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_cold_tiles.sh $<TARGET_FILE:covmission>
                 ${CMAKE_CURRENT_SOURCE_DIR}/short.toml ${CMAKE_CURRENT_BINARY_DIR}/work-cold)
add_test(NAME mission.drop_options_are_validated
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_options.sh $<TARGET_FILE:covmission>
                 ${CMAKE_CURRENT_BINARY_DIR}/work-options)
# Release: ~20 s of CPU for the two runs of each (the lossy runs ~1.5x longer: repair
# publications); the ASan + UBSan Debug build is 10-20x slower.
if(COV_SANITIZE)
  set(_mission_timeout 1500)
else()
  set(_mission_timeout 300)
endif()
set_tests_properties(mission.short_mission_completes_and_is_deterministic
                     mission.lossy_30pct_nav_and_tiles_completes_conservative_and_exact
                     mission.l_shape_with_a_hole_completes_honestly_inside_the_polygon
                     mission.cold_tiles_change_no_map_byte_and_no_decision
                     PROPERTIES TIMEOUT ${_mission_timeout})
set_tests_properties(mission.drop_options_are_validated PROPERTIES TIMEOUT 60)
if(TARGET covmap)
  add_test(NAME mission.log_channels_log_only_those_and_covmap_rebuilds_the_map_from_them
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_log_channels.sh $<TARGET_FILE:covmission>
                   $<TARGET_FILE:covmap> ${CMAKE_CURRENT_SOURCE_DIR}/short.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/work-log-channels)
  set_tests_properties(mission.log_channels_log_only_those_and_covmap_rebuilds_the_map_from_them
                       PROPERTIES TIMEOUT ${_mission_timeout})
endif()
