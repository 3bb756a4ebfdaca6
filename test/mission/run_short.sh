#!/usr/bin/env bash
# GIVEN the short scenario (90 m x 60 m box) and one seed
# WHEN covmission runs it twice
# THEN it completes with the objective met in truth, the estimate is not above
#      the actual coverage (+0.005), and both runs give a byte-identical LCM log,
#      map files and summary (wall-clock fields excepted)
set -euo pipefail
exe=$1 cfg=$2 work=$3
. "$(dirname "${BASH_SOURCE[0]}")/twice.sh"
run_twice "$exe" "$cfg" "$work"
python3 - "$work/a/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
c = s["coverage"]
print("tracks", s["tracks"], "coverage", c)
assert s["complete"], "mission did not complete: " + s["end_reason"]
assert c["estimated"] > 0.985, "objective not met in the estimate"
assert c["estimated"] <= c["actual"] + 0.005, "estimate above actual + 0.005"
assert c["actual"] >= 0.985, "objective not met in truth"
for k in ("planner", "seed", "complete", "tracks", "path_length_m", "mission_time_s",
          "wall_time_s", "criterion16", "max_track_deviation_m", "max_nav_error_m", "planner_ms"):
    assert k in s, "summary.json lacks " + k
# the path report: survey + transit = path, efficiency = path / the reference
p, sv, tr = s["path_length_m"], s["survey_m"], s["transit_m"]
assert 0 < sv < p and 0 < tr < p, "survey_m %g / transit_m %g outside (0, %g)" % (sv, tr, p)
assert abs(sv + tr - p) < 1e-3, "survey_m + transit_m = %g != path_length_m %g" % (sv + tr, p)
assert abs(s["efficiency"] - p / s["ideal_lawnmower_m"]) < 1e-5, "efficiency != path / ideal"
# the decision times: one per decision (each track's, and the last that stops)
pm = s["planner_ms"]
assert len(pm["each"]) == s["tracks"] + 1, "%d decision times for %d tracks" % (len(pm["each"]), s["tracks"])
assert pm["max"] == max(pm["each"]), "planner_ms max %g != max of each" % pm["max"]
print("OK")
PY
