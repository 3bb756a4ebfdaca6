#!/bin/sh
# regen.sh - regenerate the covreplay regression logs and their goldens.
#
#   test/data/regen.sh [BUILD_DIR]      (default: build)
#
# Needs covmission, covreplay and covreplay_logtool built in BUILD_DIR. Each log
# is a short covmission mission of the scenario covreplay.toml (a 120 m x 80 m
# box), with COVERAGE_TILE and TRUTH stripped to keep it small: covreplay
# recomputes the tiles, and --check compares only the channels a log holds.
# NAME.golden holds covreplay's deterministic numbers for NAME.lcmlog
# (covreplay --golden). A changed golden is a deliberate, reviewed diff: run
# this, look at `git diff test/data`, and commit the logs and goldens together.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
case $build in /*) ;; *) build=$(pwd)/$build ;; esac
mission=$build/tools/covmission/covmission
replay=$build/tools/covreplay/covreplay
tool=$build/test/covreplay/covreplay_logtool
for b in "$mission" "$replay" "$tool"; do
  [ -x "$b" ] || { echo "regen.sh: $b not built (cmake --build $build --target covmission covreplay covreplay_logtool)" >&2; exit 2; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# name | mission seconds | covmission options
while IFS='|' read -r name secs opts; do
  [ -n "$name" ] || continue
  sed "s/^max_mission_s = .*/max_mission_s = $secs/" "$here/covreplay.toml" > "$tmp/$name.toml"
  # shellcheck disable=SC2086
  "$mission" --config "$tmp/$name.toml" --out "$tmp/$name" --no-images --quiet $opts
  "$tool" drop "$tmp/$name/mission.lcmlog" "$here/$name.lcmlog" COVERAGE_TILE,TRUTH
  "$replay" --config "$here/covreplay.toml" --out "$tmp/$name.replay" --no-log --quiet --check \
            --golden "$here/$name.golden" "$here/$name.lcmlog"
  echo "regen.sh: $name.lcmlog ($(wc -c < "$here/$name.lcmlog") bytes), $name.golden"
done <<'LIST'
adaptive|400|--planner adaptive --seed 1
lawnmower|250|--planner lawnmower --seed 2
sand_confident|400|--planner adaptive --stop-rule confident --seabed sand-10m --seed 3
LIST
