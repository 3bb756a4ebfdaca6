# test/fuzz: the libFuzzer targets (clang only) and, in every build with tests,
# their corpus replay.
#
# 1. Normal build (GCC or clang, COV_BUILD_FUZZ=OFF, COV_BUILD_TESTS=ON; this
#    directory is then added by test/CMakeLists.txt): each target's
#    LLVMFuzzerTestOneInput is linked with replay_main.cpp (no libFuzzer) into
#    fuzz_replay_<t>, and CTest gets fuzz.replay.<t>: every file of corpus/<t>/
#    and regress/<t>/ run once. Under COV_SANITIZE=ON (scripts/test.sh with
#    SANITIZE=1) that is an ASan+UBSan replay of every committed input.
#
# 2. Fuzz build (COV_BUILD_FUZZ=ON, clang; added by the top-level CMakeLists.txt,
#    or by test/CMakeLists.txt when tests are on too): the libFuzzer executables
#    fuzz_<t>. Configure a SEPARATE build with clang:
#
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCOV_BUILD_FUZZ=ON \
#     -DCOV_SANITIZE=ON -DCOV_BUILD_TESTS=OFF -DCOV_BUILD_BENCH=OFF -DCOV_WITH_OPENCV=OFF
#
# (scripts/fuzz.sh does that, builds and runs each target). See README.md.
set(COV_FUZZ_TARGETS curve_csv mapfile config lcm_handlers lcmlog pd0 nmea)
set(COV_FUZZ_CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(COV_FUZZ_REGRESS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/regress)
find_package(ZLIB REQUIRED)

# Sources and libraries per target, shared by both builds. The event-log
# reader (daemons/common/src/lcmlog.cpp) is compiled into fuzz_lcmlog rather
# than linked from cov_daemon_common: the harness includes its header with
# private made public (see fuzz_lcmlog.cpp), and one small file keeps the
# target self-contained.
set(_fz_src_curve_csv fuzz_curve_csv.cpp)
set(_fz_lib_curve_csv cov::core)
set(_fz_src_mapfile fuzz_mapfile.cpp)
set(_fz_lib_mapfile cov::io cov::core ZLIB::ZLIB)
set(_fz_src_config fuzz_config.cpp)
set(_fz_lib_config cov_map cov_plan_config cov_sim_config cov_nav_config cov_daemon_common)
set(_fz_src_lcm_handlers fuzz_lcm_handlers.cpp)
set(_fz_lib_lcm_handlers cov_map cov_nav cov_wire cov_daemon_common cov::lcmtypes_cpp)
set(_fz_src_lcmlog fuzz_lcmlog.cpp ${PROJECT_SOURCE_DIR}/daemons/common/src/lcmlog.cpp)
set(_fz_lib_lcmlog "")
set(_fz_src_pd0 fuzz_pd0.cpp)
set(_fz_lib_pd0 cov_import)
set(_fz_src_nmea fuzz_nmea.cpp)
set(_fz_lib_nmea cov_import)
set(_fz_inc_lcmlog ${PROJECT_SOURCE_DIR}/tools/covreplay ${PROJECT_SOURCE_DIR}/daemons/common/include)

# The inputs of target t: corpus/<t> and, when present, regress/<t>. A new
# regress/<t>/ directory re-runs the configure (the directory's time stamp is a
# configure dependency); new files in existing directories need nothing, the
# replay lists the directories when it runs.
function(cov_fuzz_inputs t out)
  set(_dirs ${COV_FUZZ_CORPUS_DIR}/${t})
  if(IS_DIRECTORY ${COV_FUZZ_REGRESS_DIR}/${t})
    list(APPEND _dirs ${COV_FUZZ_REGRESS_DIR}/${t})
  endif()
  set(${out} ${_dirs} PARENT_SCOPE)
endfunction()
if(IS_DIRECTORY ${COV_FUZZ_REGRESS_DIR})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${COV_FUZZ_REGRESS_DIR})
endif()

# ---- 1. corpus replay in the normal build (no libFuzzer) ----------------------
if(NOT COV_BUILD_FUZZ)
  if(NOT COV_BUILD_TESTS)
    return()
  endif()
  foreach(t ${COV_FUZZ_TARGETS})
    # config, lcm_handlers and lcmlog need the daemons' libraries
    if(NOT t MATCHES "^(curve_csv|mapfile)$" AND NOT COV_BUILD_DAEMONS)
      continue()
    endif()
    add_executable(fuzz_replay_${t} replay_main.cpp ${_fz_src_${t}})
    target_link_libraries(fuzz_replay_${t} PRIVATE ${_fz_lib_${t}})
    if(_fz_inc_${t})
      target_include_directories(fuzz_replay_${t} PRIVATE ${_fz_inc_${t}})
    endif()
    target_compile_features(fuzz_replay_${t} PRIVATE cxx_std_17)
    cov_fuzz_inputs(${t} _dirs)
    add_test(NAME fuzz.replay.${t} COMMAND fuzz_replay_${t} ${_dirs})
    # pass = exit status 0 (no PASS_REGULAR_EXPRESSION: it would make CTest
    # ignore the exit status, e.g. LeakSanitizer's at exit)
    set_tests_properties(fuzz.replay.${t} PROPERTIES LABELS fuzz TIMEOUT 300)
  endforeach()
  return()
endif()

# ---- 2. libFuzzer targets (clang) ---------------------------------------------
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "COV_BUILD_FUZZ needs clang (CC=clang CXX=clang++): fuzz targets skipped")
  return()
endif()
if(NOT COV_BUILD_DAEMONS)
  message(WARNING "COV_BUILD_FUZZ needs COV_BUILD_DAEMONS=ON: fuzz targets skipped")
  return()
endif()

# Sanitizers: COV_SANITIZE=ON already gives every target ASan+UBSan; otherwise
# add them here to the fuzzers and to the libraries they exercise.
set(_fz_san "")
if(NOT COV_SANITIZE)
  set(_fz_san -fsanitize=address,undefined -fno-sanitize-recover=undefined
              -fno-omit-frame-pointer)
endif()

# Coverage instrumentation (SanitizerCoverage) for the project libraries the
# fuzzers exercise, so libFuzzer sees their edges. target_compile_options on
# targets of other directories is allowed; it only affects this build tree.
set(_fz_libs libcov libcov_io cov_common_core cov_daemon_common cov_wire cov_map cov_nav_shell
             cov_nav cov_nav_config cov_plan cov_plan_config cov_sim cov_sim_config cov_import)
foreach(lib ${_fz_libs})
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${_fz_san})
    if(_fz_san)
      target_link_options(${lib} INTERFACE ${_fz_san})
    endif()
  endif()
endforeach()

# fuzz_<t>: a libFuzzer executable, corpus in corpus/<t>/ (and regress/<t>/).
foreach(t ${COV_FUZZ_TARGETS})
  add_executable(fuzz_${t} ${_fz_src_${t}})
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${_fz_san})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${_fz_san})
  target_link_libraries(fuzz_${t} PRIVATE ${_fz_lib_${t}})
  if(_fz_inc_${t})
    target_include_directories(fuzz_${t} PRIVATE ${_fz_inc_${t}})
  endif()
  target_compile_definitions(fuzz_${t} PRIVATE COV_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# Corpus replay with the libFuzzer binaries (-runs=0: each input once, no
# fuzzing), same test names as in the normal build. Only when tests are
# enabled in this build; scripts/fuzz.sh replays by itself (see README.md).
if(COV_BUILD_TESTS)
  foreach(t ${COV_FUZZ_TARGETS})
    cov_fuzz_inputs(${t} _dirs)
    add_test(NAME fuzz.replay.${t} COMMAND fuzz_${t} -runs=0 ${_dirs})
    set_tests_properties(fuzz.replay.${t} PROPERTIES LABELS fuzz TIMEOUT 300)
  endforeach()
endif()

# Seed generator (not a fuzzer): fuzz_make_seeds <source dir> <corpus dir>.
add_executable(fuzz_make_seeds make_seeds.cpp ${PROJECT_SOURCE_DIR}/daemons/common/src/lcmlog.cpp)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tools/covreplay
                           ${PROJECT_SOURCE_DIR}/daemons/common/include)
target_link_libraries(fuzz_make_seeds PRIVATE cov_map cov::io cov::lcmtypes_cpp)
target_compile_options(fuzz_make_seeds PRIVATE ${_fz_san})
target_link_options(fuzz_make_seeds PRIVATE ${_fz_san})
