# libcov: the C11 coverage core (libc + libm only).
add_library(libcov
  src/status.c
  src/curve.c
  src/hist.c
  src/look.c
  src/look_table.c
  src/grid.c
  src/tile_store.c
  src/pass.c
  src/criteria.c
  src/criteria_parts.c
  src/criteria_cache.c
  src/info.c
  src/ref.c
  src/polygon.c
  src/legs.c)
add_library(cov::core ALIAS libcov)
set_target_properties(libcov PROPERTIES OUTPUT_NAME cov
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(libcov PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(libcov PUBLIC m)
# Let the compiler inline libcov's exported functions where libcov itself calls
# them (cov_q16_to_miss in every per-level loop, cov_hist_mean_max and
# cov_entropy_bits in the planner's per-cell entropies): in position-independent
# code it otherwise keeps every such call, in case the symbol were interposed,
# which libcov does not support. Values are unchanged: no FP contraction in ISO
# C11 (-std=c11 means -ffp-contract=off), so an inlined function computes the
# same doubles.
target_compile_options(libcov PRIVATE
  $<$<C_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)

# cov::io — the map file (checkpoint) format (libc + zlib: CRC-32) and the
# cold-tile codecs (zlib, zstd).
find_package(ZLIB REQUIRED)
find_package(zstd CONFIG REQUIRED) # libzstd-dev
find_package(Threads REQUIRED)
add_library(libcov_io src/io/mapfile.c src/io/tile_zlib.c src/io/tile_zstd.c)
add_library(cov::io ALIAS libcov_io)
set_target_properties(libcov_io PROPERTIES OUTPUT_NAME cov_io
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(libcov_io PUBLIC libcov PRIVATE ZLIB::ZLIB zstd::libzstd_shared Threads::Threads)
