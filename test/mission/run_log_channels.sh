#!/usr/bin/env bash
# GIVEN the short scenario, logged with --log-channels NAV,NAV_TRAJECTORY,SONAR,VEHICLE
# WHEN covmap's shell rebuilds the map from that log (--recover-log, then SIGTERM)
# THEN the log holds those channels only, and covmap's map is covmission's
#      estimated map, byte for byte but for the header's utime and last window
#      (covmission's file records none) and the CRC over them
set -euo pipefail
mission=$1 covmap=$2 cfg=$3 work=$4
rm -rf "$work"; mkdir -p "$work"
"$mission" --config "$cfg" --seed 3 --no-images --quiet --out "$work/m" \
           --log-channels NAV,NAV_TRAJECTORY,SONAR,VEHICLE > "$work/mission.txt"
python3 - "$work/m/mission.lcmlog" <<'PY'
import struct, sys, collections
data = open(sys.argv[1], "rb").read()
at, seen = 0, collections.Counter()
while at < len(data):
    magic, _, _, clen, dlen = struct.unpack(">IqqII", data[at:at + 28])
    assert magic == 0xEDA1DA01, "not an LCM event at byte %d" % at
    seen[data[at + 28:at + 28 + clen].decode()] += 1
    at += 28 + clen + dlen
print("channels", dict(seen))
assert set(seen) == {"NAV", "NAV_TRAJECTORY", "SONAR", "VEHICLE"}, sorted(seen)
PY
"$covmap" --config "$cfg" --no-checkpoint --lcm-url memq:// --recover-log "$work/m/mission.lcmlog" \
          --map-out "$work/covmap.covmap" 2> "$work/covmap.txt" &
pid=$!
for _ in $(seq 1 3000); do # up to 300 s (sanitizer builds)
  grep -q "recovery from" "$work/covmap.txt" && break
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.1
done
kill -TERM "$pid"
wait "$pid"
cat "$work/covmap.txt"
python3 - "$work/m/map.covmap" "$work/covmap.covmap" <<'PY'
import sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
assert len(a) == len(b), "sizes %d and %d" % (len(a), len(b))
# bytes 64..79: the utime and last window id of the state saved; the last 4: the CRC
assert a[:64] == b[:64] and a[80:-4] == b[80:-4], "the maps differ"
print("OK: covmap's map from the filtered log is covmission's (%d bytes)" % len(a))
PY
