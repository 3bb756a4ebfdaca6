#!/usr/bin/env bash
# Install what is missing, build, and run the whole CTest suite.
#   BUILD_DIR   build folder (default build)
#   SANITIZE=1  build with ASan + UBSan (Debug)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
BUILD_DIR=${BUILD_DIR:-build}
args=(-G Ninja -DCOV_WERROR=ON)
if [ "${SANITIZE:-0}" = 1 ]; then
  args+=(-DCOV_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug)
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
else
  args+=(-DCMAKE_BUILD_TYPE=Release)
fi
cmake -S . -B "$BUILD_DIR" "${args[@]}"
cmake --build "$BUILD_DIR" -j"$(nproc)"
ctest --test-dir "$BUILD_DIR" -j"$(nproc)" --output-on-failure --timeout 600
