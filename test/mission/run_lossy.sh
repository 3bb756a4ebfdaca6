#!/usr/bin/env bash
# GIVEN the short scenario (90 m x 60 m box) and the seed of run_short.sh
# WHEN covmission runs it with 30 % of the NAV messages lost between the
#      navigation core and the map core, and 30 % of the COVERAGE_TILE messages
#      and COVERAGE_RESYNC requests lost between the map core and the planner's
#      mirror (twice: the losses are seeded, so the run is deterministic)
# THEN the mission completes with the objective met in truth; the estimated
#      coverage stays conservative against the actual map (the looks from the
#      true path): mean estimated <= mean actual + 0.005 and, per cell, at most
#      5 % of the cells the estimate claims (P(W >= w_thresh) >= p2) are below p2
#      in the actual map; the mirror detected gaps and repaired the missing tiles
#      tile by tile; every decision was taken on an exact mirror (equal to the
#      map core's, bit for bit); both runs give identical logs, maps and summaries.
set -euo pipefail
exe=$1 cfg=$2 work=$3
. "$(dirname "${BASH_SOURCE[0]}")/twice.sh"
run_twice "$exe" "$cfg" "$work" --drop-nav 0.3 --drop-tiles 0.3
python3 - "$work/a/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
c, h, L = s["coverage"], s["honesty16"], s["loss"]
print("tracks", s["tracks"], "coverage", c)
print("honesty16", h)
print("loss", L)
# the losses happened, at the rates asked
assert L["drop_nav"] == 0.3 and L["drop_tiles"] == 0.3, L
assert abs(L["nav_dropped"] / L["nav_sent"] - 0.3) < 0.03, "NAV loss rate off"
assert abs(L["tiles_dropped"] / L["tiles_sent"] - 0.3) < 0.03, "tile loss rate off"
assert L["requests_dropped"] > 0, "no repair request was lost"
# the mission completes
assert s["complete"], "mission did not complete: " + s["end_reason"]
assert c["estimated"] > 0.985, "objective not met in the estimate"
assert c["actual"] >= 0.985, "objective not met in truth"
# conservative against the truth: the project's honesty margin (fixed-point
# rounding errs low; 0.005 is the margin every mission result is held to) ...
assert c["estimated"] <= c["actual"] + 0.005, "estimate above actual + 0.005"
# ... and per cell: a claim P(W >= w_thresh) >= p2 = 0.95 may be wrong in truth
# at most 1 - p2 = 5 % of the time if the estimate is calibrated
assert h["claimed"] > 0.9, "the estimate claims too few cells to judge"
assert h["overclaimed_of_claimed"] <= 0.05, "more than 5 % of the claimed cells are not covered"
# gaps detected and repaired tile by tile
assert L["gaps_detected"] > 0 and L["tiles_missing_detected"] > 0, "no gap detected"
assert L["repair_requests"] > 0 and L["tiles_repaired"] > 0, "nothing repaired"
assert L["tiles_repaired"] >= 0.95 * L["tiles_missing_detected"], "missing tiles left unrepaired"
assert L["final_mirror_exact"], "the mirror does not equal the final map"
# never a decision on an inexact mirror
assert L["decisions"] == s["tracks"] + 1, "a decision is missing"
assert L["decisions_on_exact_mirror"] == L["decisions"], "a decision on an inexact mirror"
assert L["decisions_mirror_equal_map"] == L["decisions"], "a decision on a mirror unequal to the map"
assert L["all_decisions_exact"]
print("OK")
PY
