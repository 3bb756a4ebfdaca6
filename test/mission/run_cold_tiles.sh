#!/usr/bin/env bash
# GIVEN the short scenario, once as it is and once with [map] cold_after_s = 10
#      (tiles unwritten for 10 s of message time kept compressed in covmission's
#      maps and the planner's mirror, which compresses each tile as it arrives
#      and refreshes the planner's criteria at each status)
# WHEN covmission runs both on one seed
# THEN the estimated and desired map files are byte-identical, the believed and
#      actual maps hold the same tiles and values (their change stamps differ:
#      with cold tiles those cores apply the open leg when they cool, in other
#      batches), and summary.json is the same (wall-clock fields excepted):
#      compression changes no value and no decision
set -euo pipefail
exe=$1 cfg=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
sed 's/^cell_m = 0.5 .*/&\ncold_after_s = 10.0/' "$cfg" > "$work/cold.toml"
grep -q '^cold_after_s = 10.0' "$work/cold.toml" || { echo "FAIL: no cold_after_s in $work/cold.toml"; exit 1; }
"$exe" --config "$cfg" --seed 4 --out "$work/hot" --no-images --no-log --quiet
"$exe" --config "$work/cold.toml" --seed 4 --out "$work/cold" --no-images --no-log --quiet
for f in map.covmap desired.covmap; do
  cmp "$work/hot/$f" "$work/cold/$f" || { echo "FAIL: $f differs with cold tiles"; exit 1; }
done
python3 - "$work/hot" "$work/cold" <<'PY'
import struct, sys
def tiles(path):  # map file (libcov/mapfile.h): header, then (tx, ty, stamp, values) records
    b = open(path, "rb").read()
    head = 16 + struct.unpack_from("<I", b, 12)[0]
    k = struct.unpack_from("<I", b, 48)[0]
    rec = 16 + 2 * 1024 * k
    assert (len(b) - head - 4) % rec == 0, path + ": not whole records"
    out = {}
    for at in range(head, len(b) - 4, rec):
        tx, ty = struct.unpack_from("<II", b, at)
        out[(tx, ty)] = b[at + 16:at + rec]
    return b[16:56] + b[64:head], out
for f in ("believed.covmap", "actual.covmap"):
    (ha, a), (hb, bb) = tiles(sys.argv[1] + "/" + f), tiles(sys.argv[2] + "/" + f)
    assert ha == hb, f + ": headers differ"
    assert a.keys() == bb.keys(), f + ": other tiles allocated"
    bad = [t for t in a if a[t] != bb[t]]
    assert not bad, "%s: %d tiles differ in values, e.g. %s" % (f, len(bad), bad[0])
    print("%s: %d tiles, values equal" % (f, len(a)))
PY
strip() { grep -v -E '"wall_time_s"|"planner_ms"|"track_wall_time_s"' "$1"; }
diff <(strip "$work/hot/summary.json") <(strip "$work/cold/summary.json") \
  || { echo "FAIL: summary.json differs with cold tiles"; exit 1; }
echo "OK: cold tiles change no map byte and no decision ($(grep -o '"tracks": [0-9]*' "$work/cold/summary.json"))"
