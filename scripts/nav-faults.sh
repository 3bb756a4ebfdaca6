#!/usr/bin/env bash
# nav-faults.sh - the fault goals of docs/navigation.md: seeded covmission missions
# with an injected fault ([sim] fault_*), then per fault the resets, the fixes the
# filter needed to recover (those of the run of gated fixes that ends in its last
# reset, that reset included, that agree with the reset's fix: outliers passed over
# are not counted; the longest run is shown with them), the surfacings after it
# inside the 95 % band, and honesty:
# estimated <= actual + 0.005, and the share of cells the estimate claims that the
# actual map does not (summary.json honesty16).
#
#   scripts/nav-faults.sh [--runs N] [--jobs J] [--profile P] [--out DIR] [--build DIR]
#
# Faults: gps-jump (every fix of the second surfacing 300 m east) and compass-step
# (the compass error steps by 30 deg 1500 s after the start). An experiment, not a
# test: it prints a table and keeps every run's summary.json and nav_report.json.
# Defaults: 20 runs, 2 jobs, profile default, out/nav-faults, build/.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=20 jobs=2 profile=default out=out/nav-faults build=build
while [ $# -gt 0 ]; do
  case $1 in
    --runs) runs=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --profile) profile=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "nav-faults.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
mission=$build/tools/covmission/covmission
[ -x "$mission" ] || { echo "nav-faults.sh: $mission not built" >&2; exit 2; }
mkdir -p "$out"
base=$out/base.toml
sed "s/^profile = .*/profile = \"$profile\"/" daemons/etc/libcov.toml > "$base"
sed -e 's/^# fault_gps_offset_m = [^ ]*/fault_gps_offset_m = 300.0/' "$base" > "$out/gps-jump.toml"
sed -e 's/^# fault_compass_step_deg = [^ ]*/fault_compass_step_deg = 30.0/' \
    -e 's/^# fault_compass_step_at_s = [^ ]*/fault_compass_step_at_s = 1500.0/' \
    "$base" > "$out/compass-step.toml"
grep -q '^fault_gps_offset_m = 300' "$out/gps-jump.toml" &&
  grep -q '^fault_compass_step_deg = 30' "$out/compass-step.toml" ||
  { echo "nav-faults.sh: daemons/etc/libcov.toml has no commented fault_* keys" >&2; exit 2; }
for f in gps-jump compass-step; do
  seq 1 "$runs" | xargs -P "$jobs" -I{} "$mission" --config "$out/$f.toml" --seed {} \
    --no-images --no-log --quiet --out "$out/$f/{}" > /dev/null
done
python3 - "$out" "$runs" <<'PY'
import json, sys
out, runs = sys.argv[1], int(sys.argv[2])
print("| fault | runs | resets | recovered within 3 fixes | longest gated run | surfacings after it in band | honest | max est-act | cells overclaimed |")
print("|---|---|---|---|---|---|---|---|---|")

def agree(a, b):  # covnav's rule, with the shipped gps_gate_chi2 and max_speed_mps
    reach = (13.8155 * (a["fix_var_m2"] + b["fix_var_m2"])) ** 0.5 + \
        5.0 * abs(a["utime"] - b["utime"]) * 1e-6
    return ((a["x_m"] - b["x_m"]) ** 2 + (a["y_m"] - b["y_m"]) ** 2) ** 0.5 <= reach

for f in ("gps-jump", "compass-step"):
    resets = within3 = s_all = s_in = honest = longest = 0
    over, cells = -1.0, 0.0
    for seed in range(1, runs + 1):
        d = f"{out}/{f}/{seed}"
        s = json.load(open(f"{d}/summary.json"))
        fixes = json.load(open(f"{d}/nav_report.json"))["fixes"]
        c = s["coverage"]
        honest += c["estimated"] <= c["actual"] + 0.005
        over = max(over, c["estimated"] - c["actual"])
        cells = max(cells, s["honesty16"]["overclaimed"])
        last = max((i for i, x in enumerate(fixes) if x["outcome"] == "reset"), default=-1)
        resets += sum(x["outcome"] == "reset" for x in fixes)
        if last < 0:
            continue
        n = 1
        while last - n >= 0 and fixes[last - n]["outcome"] == "gated":
            n += 1
        longest = max(longest, n)
        # the fixes it took: those of the run that agree with the reset's fix
        # (the outliers passed over are not fixes of the new position)
        good = sum(agree(fixes[last - i], fixes[last]) for i in range(n))
        within3 += good <= 3
        after = [x for x in fixes[last + 1:] if x["surfacing"] and x["outcome"] == "accepted"]
        s_all += len(after)
        s_in += sum(x["nis"] <= 7.37776 for x in after)
    print(f"| {f} | {runs} | {resets} | {within3}/{runs} | {longest} | {s_in}/{s_all} | {honest}/{runs} | "
          f"{over:+.4f} | {100 * cells:.3f} % |")
PY
