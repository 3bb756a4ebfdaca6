# test/fuzz: libFuzzer targets (clang only). Added by the top-level
# CMakeLists.txt when COV_BUILD_FUZZ=ON; configure a SEPARATE build with clang:
#
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCOV_BUILD_FUZZ=ON \
#     -DCOV_SANITIZE=ON -DCOV_BUILD_TESTS=OFF -DCOV_BUILD_BENCH=OFF -DCOV_WITH_OPENCV=OFF
#
# (scripts/fuzz.sh does that, builds and runs each target). See README.md.
if(NOT COV_BUILD_FUZZ)
  return()
endif()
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
set(_fz_libs libcov libcov_io cov_common_core cov_daemon_common cov_tile_codec cov_map cov_nav_shell
             cov_nav cov_nav_config cov_plan cov_plan_config cov_sim cov_sim_config)
foreach(lib ${_fz_libs})
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${_fz_san})
    if(_fz_san)
      target_link_options(${lib} INTERFACE ${_fz_san})
    endif()
  endif()
endforeach()

set(COV_FUZZ_CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# cov_add_fuzzer(name SOURCES ... LIBS ...): executable fuzz_<name>, corpus in
# corpus/<name>/ (and regress/<name>/ when present).
function(cov_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${F_SOURCES})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${_fz_san})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${_fz_san})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_compile_definitions(fuzz_${name} PRIVATE
    COV_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

cov_add_fuzzer(curve_csv SOURCES fuzz_curve_csv.cpp LIBS cov::core)
find_package(ZLIB REQUIRED)
cov_add_fuzzer(mapfile SOURCES fuzz_mapfile.cpp LIBS cov::io cov::core ZLIB::ZLIB)
cov_add_fuzzer(config SOURCES fuzz_config.cpp
               LIBS cov_map cov_plan_config cov_sim_config cov_nav_config cov_daemon_common)
cov_add_fuzzer(lcm_handlers SOURCES fuzz_lcm_handlers.cpp
               LIBS cov_map cov_nav cov_nav_shell cov_daemon_common cov::lcmtypes_cpp)
# covreplay's reader is one self-contained file: compile it in (instrumented).
cov_add_fuzzer(lcmlog SOURCES fuzz_lcmlog.cpp ${PROJECT_SOURCE_DIR}/daemons/common/src/lcmlog.cpp
               LIBS)
target_include_directories(fuzz_lcmlog PRIVATE ${PROJECT_SOURCE_DIR}/tools/covreplay
                           ${PROJECT_SOURCE_DIR}/daemons/common/include)

# Corpus replay (no fuzzing): each input once. Only when tests are enabled in
# this build; CI can also call the binaries directly (see README.md).
if(COV_BUILD_TESTS)
  foreach(t curve_csv mapfile config lcm_handlers lcmlog)
    set(_dirs ${COV_FUZZ_CORPUS_DIR}/${t})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regress/${t})
      list(APPEND _dirs ${CMAKE_CURRENT_SOURCE_DIR}/regress/${t})
    endif()
    add_test(NAME fuzz_replay_${t} COMMAND fuzz_${t} -runs=0 ${_dirs})
  endforeach()
endif()

# Seed generator (not a fuzzer): fuzz_make_seeds <source dir> <corpus dir>.
add_executable(fuzz_make_seeds make_seeds.cpp ${PROJECT_SOURCE_DIR}/daemons/common/src/lcmlog.cpp)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tools/covreplay
                           ${PROJECT_SOURCE_DIR}/daemons/common/include)
target_link_libraries(fuzz_make_seeds PRIVATE cov_map cov::io cov::lcmtypes_cpp)
target_compile_options(fuzz_make_seeds PRIVATE ${_fz_san})
target_link_options(fuzz_make_seeds PRIVATE ${_fz_san})
