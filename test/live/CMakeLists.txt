# The live system over real UDP multicast LCM (scripts/live.sh, short version),
# and covsim's [sim] seabed_curve key.
if(NOT TARGET covsim OR NOT TARGET covnav OR NOT TARGET covmap OR NOT TARGET covplan
   OR NOT TARGET covwait)
  return()
endif()
find_program(COV_LCM_LOGGER lcm-logger)

# test/live/faults.sh's helper: SIGKILL a process the moment a file is created
add_executable(kill_on_create kill_on_create.cpp)

add_executable(test_sim_seabed test_sim_seabed.cpp)
target_link_libraries(test_sim_seabed PRIVATE cov_sim_config GTest::gtest_main)
target_compile_definitions(test_sim_seabed PRIVATE
  COV_TEST_CONFIG="${PROJECT_SOURCE_DIR}/daemons/etc/libcov.toml"
  COV_LIVE_CONFIG="${PROJECT_SOURCE_DIR}/scripts/live-small.toml")
gtest_discover_tests(test_sim_seabed TEST_PREFIX "live." DISCOVERY_TIMEOUT 30)

if(COV_LCM_LOGGER)
  set(_live_env
    "COVSIM=$<TARGET_FILE:covsim>" "COVNAV=$<TARGET_FILE:covnav>"
    "COVMAP=$<TARGET_FILE:covmap>" "COVPLAN=$<TARGET_FILE:covplan>"
    "COVWAIT=$<TARGET_FILE:covwait>" "LCM_LOGGER=${COV_LCM_LOGGER}")
  # the instrumented (ASan + UBSan) daemons cannot keep up with 25x real time
  if(COV_SANITIZE)
    set(_live_args --random-port --speedup 5 --timeout 240)
    set(_live_timeout 300)
  else()
    # 10x, not 25x: lcm-logger (LCM 1.3.1) subscribes ".*" through one queue of
    # 30 messages; at 25x (~800 messages/s) a 40 ms stall of the logger on a
    # loaded 2-core machine dropped messages from the log (seen once in CI:
    # HEADING/DVL/NAV missing from the log for 0.4 s of mission time, so the
    # replay differed from the live map although covnav had received them).
    set(_live_args --random-port --speedup 10 --timeout 90)
    set(_live_timeout 150)
  endif()
  if(TARGET covreplay)
    list(APPEND _live_env "COVREPLAY=$<TARGET_FILE:covreplay>")
    # A run whose log lost messages (lcm-logger fell behind; shown by covreplay
    # --info "missing" on the fixed-rate channels: seen about once in 25 runs
    # on this 2-core machine when loaded) cannot replay to the live map: it is
    # run once more. A difference with a complete log fails at once.
    list(APPEND _live_args --require-replay --retry-lost-log 1)
  else()
    list(APPEND _live_env "COVREPLAY=/nonexistent/covreplay")
  endif()
  # Crash and restart (issue 7): an undisturbed lockstep run, then 7 kill -9 of
  # each of covmap, covnav and covplan at random moments (21 kills; every third
  # covmap kill during its checkpoint write); every final map must equal the
  # undisturbed one bit for bit.
  if(COV_SANITIZE)
    set(_faults_env FAULTS_SPEEDUP=4 FAULTS_TIMEOUT=400)
    set(_faults_timeout 2400)
  else()
    set(_faults_env FAULTS_SPEEDUP=10 FAULTS_TIMEOUT=150)
    set(_faults_timeout 900)
  endif()
  add_test(NAME live.faults_kill9_restart
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults.sh 7 1 covmap covnav covplan)
  set_tests_properties(live.faults_kill9_restart PROPERTIES
    ENVIRONMENT "${_live_env};${_faults_env};KILL_ON_CREATE=$<TARGET_FILE:kill_on_create>"
    TIMEOUT ${_faults_timeout} SKIP_RETURN_CODE 4 RUN_SERIAL TRUE LABELS "live;udpm;faults")
  add_test(NAME live.udpm_short_mission
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/live.sh ${_live_args})
  # exit 4: no multicast route on this host -> skipped, with the fix in the output
  set_tests_properties(live.udpm_short_mission PROPERTIES
    ENVIRONMENT "${_live_env}" TIMEOUT ${_live_timeout} SKIP_RETURN_CODE 4 RUN_SERIAL TRUE
    LABELS "live;udpm")
endif()
