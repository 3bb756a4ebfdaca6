# twice.sh - sourced by run_short.sh and run_lossy.sh: run covmission twice on
# one seed and require byte-identical logs and maps and the same summary
# (wall-clock fields excepted). usage: run_twice EXE CFG WORK [covmission args...]
run_twice() {
  local exe=$1 cfg=$2 work=$3 r f
  shift 3
  rm -rf "$work"; mkdir -p "$work"
  for r in a b; do
    "$exe" --config "$cfg" --seed 3 "$@" --out "$work/$r" --no-images --quiet
  done
  for f in mission.lcmlog map.covmap desired.covmap believed.covmap actual.covmap; do
    cmp "$work/a/$f" "$work/b/$f" || { echo "FAIL: $f differs between two runs of one seed"; exit 1; }
  done
  strip() { grep -v -E '"wall_time_s"|"planner_ms"|"track_wall_time_s"' "$1"; }
  diff <(strip "$work/a/summary.json") <(strip "$work/b/summary.json") \
    || { echo "FAIL: summary.json differs"; exit 1; }
}
