#!/usr/bin/env bash
# faults.sh - crash and restart without losing data (CTest live.faults_*).
#
# GIVEN the short live mission over real UDP multicast, covsim --lockstep and
#       the three daemons under a systemd-like supervisor with --recover-log
#       on the log lcm-logger is recording
# WHEN  it runs once undisturbed, then once per NAMES with kill -9 of those
#       daemons at random moments (every third covmap kill during its
#       checkpoint write)
# THEN  every mission completes, every recovery found its splice point, the
#       replay of each log equals its live map, and every final map equals
#       the undisturbed run's, bit for bit (grid CRC-32).
#       (A run whose log lost messages, lcm-logger having fallen behind, is
#       run once more: scripts/live.sh --retry-lost-log, exit 6.)
#
# usage: test/live/faults.sh KILLS SEED NAMES...   (NAMES: covmap, covnav,
#        covplan or comma lists); environment as scripts/live.sh; exit 4 when
#        multicast does not work here (skipped).
set -u -o pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
live=$here/../../scripts/live.sh
kills=$1 seed=$2
shift 2
speedup=${FAULTS_SPEEDUP:-10}
timeout=${FAULTS_TIMEOUT:-150}
work=$(mktemp -d "${TMPDIR:-/tmp}/covfaults.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT
common=(--random-port --lockstep --speedup "$speedup" --timeout "$timeout" --require-replay
        --retry-lost-log 1)

bash "$live" "${common[@]}" --recover --out "$work/ref" >"$work/ref.out" 2>&1
rc=$?
cat "$work/ref.out"
[ "$rc" = 4 ] && exit 4
[ "$rc" = 0 ] || { echo "faults.sh: the undisturbed run failed (status $rc)"; exit 1; }
ref=$(cat "$work/ref/live.crc32")
echo "faults.sh: undisturbed run: final map crc32 $ref"

failed=0 total=0 during=0
for names in "$@"; do
    o=$work/kill-${names//,/-}
    bash "$live" "${common[@]}" --kill "$names" --kills "$kills" --kill-seed "$seed" \
        --out "$o" >"$o.out" 2>&1
    rc=$?
    cat "$o.out"
    n=$(grep -c . "$o/kills.log" 2>/dev/null)
    d=$(grep -c 'during the write' "$o/kills.log" 2>/dev/null)
    total=$((total + n)); during=$((during + d))
    got=$(cat "$o/live.crc32" 2>/dev/null || echo none)
    if [ "$rc" != 0 ]; then
        echo "faults.sh: --kill $names: the run failed (status $rc)"; failed=1
        tail -n 20 "$o"/cov{map,nav,plan,sim}.log 2>/dev/null
    elif [ "$got" != "$ref" ]; then
        echo "faults.sh: --kill $names: FINAL MAP DIFFERS: crc32 $got, undisturbed $ref"; failed=1
        grep -h "recovery from" "$o"/cov{map,nav,plan}.log
    else
        echo "faults.sh: --kill $names: $n kills ($d during a checkpoint write): final map == undisturbed (crc32 $got)"
    fi
    if [ -s "$o/covmap.checkpoint" ] && ! "${COVWAIT:-covwait}" --map-checksum "$o/covmap.checkpoint" >/dev/null; then
        echo "faults.sh: --kill $names: the checkpoint left behind does not load"; failed=1
    fi
done
echo "faults.sh: $total kills in total, $during during a checkpoint write"
exit "$failed"
