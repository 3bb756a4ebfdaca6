#!/usr/bin/env bash
# Benchmarks (Release). Prints Google Benchmark output and the summary table.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target bench_pass bench_plan
./build/test/bench/bench_pass --benchmark_min_time=0.5 "$@"
./build/test/bench/bench_plan
