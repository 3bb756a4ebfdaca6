# covmission: a short closed-loop mission in CTest, and its determinism.
if(NOT TARGET covmission)
  return()
endif()
add_test(NAME mission.short_mission_completes_and_is_deterministic
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh $<TARGET_FILE:covmission>
                 ${CMAKE_CURRENT_SOURCE_DIR}/short.toml ${CMAKE_CURRENT_BINARY_DIR}/work)
# Release: ~20 s of CPU for the two runs; the ASan + UBSan Debug build is 10-20x slower.
if(COV_SANITIZE)
  set(_mission_timeout 1500)
else()
  set(_mission_timeout 300)
endif()
set_tests_properties(mission.short_mission_completes_and_is_deterministic PROPERTIES TIMEOUT ${_mission_timeout})
