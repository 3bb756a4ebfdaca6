#!/usr/bin/env bash
# GIVEN the short scenario's box cut to an L (90 m x 30 m foot, 40 m x 30 m
#       upright) with a 20 m x 14 m keep-out hole in its foot, legs along the
#       L's long axis (survey_heading_deg removed), and one seed
# WHEN covmission runs it twice
# THEN it completes with the objective met in truth over the L less the hole,
#      the estimate is not above the actual coverage (+0.005), both runs are
#      byte-identical, and every planned track keeps inside the L and out of
#      the hole but for its run-in (or, for an edge track outside the L, within
#      the sonar's reach of it)
set -euo pipefail
exe=$1 cfg=$2 work=$3
l_cfg=$work.toml # beside the work folder, which run_twice empties
mkdir -p "$(dirname "$work")"
python3 - "$cfg" "$l_cfg" <<'PY'
import re, sys
src, dst = sys.argv[1], sys.argv[2]
s = open(src).read()
s, n = re.subn(r"(?m)^workspace = .*$",
               "workspace = [[0.0, 0.0], [90.0, 0.0], [90.0, 30.0], [40.0, 30.0], [40.0, 60.0], "
               "[0.0, 60.0]]\nholes = [[[55.0, 8.0], [75.0, 8.0], [75.0, 22.0], [55.0, 22.0]]]", s)
assert n == 1, "no [map] workspace line in " + src
s, n = re.subn(r"(?m)^survey_heading_deg = .*$\n", "", s)
assert n == 1, "no survey_heading_deg line in " + src
open(dst, "w").write(s)
PY
. "$(dirname "${BASH_SOURCE[0]}")/twice.sh"
run_twice "$exe" "$l_cfg" "$work"
python3 - "$work/a/summary.json" <<'PY'
import json, math, re, sys
s = json.load(open(sys.argv[1]))
c = s["coverage"]
print("tracks", s["tracks"], "coverage", c, "path_length_m", s["path_length_m"])
assert s["complete"], "mission did not complete: " + s["end_reason"]
assert c["estimated"] <= c["actual"] + 0.005, "estimate above actual + 0.005"
assert c["actual"] >= 0.985, "objective not met in truth"
L = [(0, 0), (90, 0), (90, 30), (40, 30), (40, 60), (0, 60)]
hole = [(55, 8), (75, 8), (75, 22), (55, 22)]
def in_ring(r, x, y):  # even-odd
    inside = False
    for (x0, y0), (x1, y1) in zip(r, r[1:] + r[:1]):
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            inside = not inside
    return inside
def inside(x, y):
    return in_ring(L, x, y) and not in_ring(hole, x, y)
run_in = 20.0
reach = 40.0  # cobble-10m's reach is below this
worst = 0.0
for t in s["tracks_list"]:
    (x0, y0), (x1, y1) = t["start_m"], t["end_m"]
    n = max(1, int(math.hypot(x1 - x0, y1 - y0) / 0.25))
    pts = [(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n) for i in range(n + 1)]
    ins = [i for i, p in enumerate(pts) if inside(*p)]
    step = math.hypot(x1 - x0, y1 - y0) / n
    if not ins:  # an edge track outside the L: within reach of it
        d = min(math.hypot(px - qx, py - qy) for px, py in pts[::8]
                for qx in range(0, 91, 2) for qy in range(0, 61, 2) if inside(qx, qy))
        assert d <= reach + run_in, "track %d is %.1f m from the L" % (t["id"], d)
        continue
    for i, p in enumerate(pts):
        off = min(abs(i - j) for j in ins) * step
        worst = max(worst, off)
        assert off <= run_in + 0.5, "track %d: a point %.1f m along it outside the L or in the hole" % (t["id"], off)
print("longest stretch outside the L or in the hole: %.1f m (run-in %.0f m)" % (worst, run_in))
print("OK")
PY
