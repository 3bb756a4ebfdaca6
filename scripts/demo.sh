#!/usr/bin/env bash
# The main job: install what is missing, build (Release), and run the default
# paper-like survey (200 m x 300 m box, 200 m tracks, drift > 20 m per track)
# with the adaptive planner, closed loop on a virtual clock.
#   OUT=DIR   output folder (default out/mission)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
OUT=${OUT:-out/mission}
./build/tools/covmission/covmission --planner adaptive --seed 1 --out "$OUT"
echo "demo: summary $OUT/summary.json; images $OUT/fig1.png $OUT/fig9.png" \
     "$OUT/mean_confidence.png $OUT/criterion16.png $OUT/paths.png;" \
     "LCM log $OUT/mission.lcmlog; map files $OUT/*.covmap"
