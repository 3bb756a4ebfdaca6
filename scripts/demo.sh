#!/usr/bin/env bash
# The main job: install what is missing, build (Release), run the demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
mkdir -p out
echo "== one simulated pass over the paper's 200 m x 300 m box (cobble-10m) =="
./build/tools/covtool/covtool pass --curve cobble-10m | tee out/pass.json
echo "== two looks on one cell =="
./build/tools/covtool/covtool look --curve cobble-10m --look 12:3 --look -15:5 --levels 0.9,0.985 \
  | tee out/look.json
echo "demo outputs: out/pass.json out/look.json"
