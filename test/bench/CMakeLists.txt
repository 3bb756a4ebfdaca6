# Benchmarks (Google Benchmark): run by hand or by scripts/bench.sh, never as
# timed tests. A smoke run (one short repetition) is registered in CTest so the
# programs cannot rot.
if(NOT COV_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)
add_executable(bench_pass bench_pass.cpp)
target_link_libraries(bench_pass PRIVATE cov::core benchmark::benchmark)
add_test(NAME bench.pass_smoke
         COMMAND bench_pass --benchmark_min_time=0.01 --benchmark_filter=/16)

if(TARGET cov_plan)
  add_executable(bench_plan bench_plan.cpp)
  target_link_libraries(bench_plan PRIVATE cov_plan cov::core benchmark::benchmark)
  target_include_directories(bench_plan PRIVATE ${PROJECT_SOURCE_DIR}/daemons/covplan)
  add_test(NAME bench.plan_smoke COMMAND bench_plan --benchmark_filter=PlannerDecision/12)
  # the 2 km survey's decision vs the full criteria (not in CTest: ~3 s, 90 MB)
  add_executable(bench_criteria bench_criteria.cpp)
  target_link_libraries(bench_criteria PRIVATE cov_plan cov::core benchmark::benchmark)
  target_include_directories(bench_criteria PRIVATE ${PROJECT_SOURCE_DIR}/daemons/covplan)
endif()

# zlib vs zstd vs lz4 on a covmission log's COVERAGE_TILE payloads (docs/tile-codec.md).
if(TARGET covmission)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
  find_package(zstd CONFIG REQUIRED)
  find_package(ZLIB REQUIRED)
  add_executable(bench_codec bench_codec.cpp)
  target_link_libraries(bench_codec PRIVATE cov::wire cov_daemon_common benchmark::benchmark
                        zstd::libzstd_shared PkgConfig::LZ4 ZLIB::ZLIB)
  target_compile_definitions(bench_codec PRIVATE COV_COVMISSION="$<TARGET_FILE:covmission>")
  add_dependencies(bench_codec covmission)
  # ~8 s in Release, most of it the short covmission run; not under ASan + UBSan,
  # where that mission alone takes minutes (the mission.* tests run it there).
  if(NOT COV_SANITIZE)
    add_test(NAME bench.codec_smoke
             COMMAND bench_codec --config ${PROJECT_SOURCE_DIR}/test/mission/short.toml
                     --stride 8 --benchmark_min_time=0.01)
  endif()
endif()
