#!/usr/bin/env bash
# live.sh - the live system over real UDP multicast LCM: covsim (N x real time),
# covnav, covmap, covplan and lcm-logger; runs a short mission until MISSION says
# done, stops everything cleanly, then replays the recorded log with covreplay
# and checks that the replayed final map equals covmap's live one.
#
# Live runs are not byte-deterministic (UDP timing); the property checked is
# that covmap's map equals a replay of the log the run recorded.
#
# Exit status: 0 ok (replay equal, or replay skipped without --require-replay);
# 1 a daemon failed, the mission did not finish in time, or the maps differ;
# 2 bad usage or missing programs; 4 multicast LCM does not work on this host
# (nothing was started); 5 covreplay missing and --require-replay given.
set -u -o pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)

url='udpm://239.255.76.67:7667?ttl=0'
build=${COV_BUILD:-$repo/build}
config=$here/live-small.toml
speedup=25
timeout=60
out=
keep=0
require_replay=0
random_port=0

usage() {
    cat <<EOF
usage: scripts/live.sh [options]
Runs covsim, covnav, covmap, covplan and lcm-logger over UDP multicast LCM, a short
mission faster than real time until MISSION done, stops them (SIGTERM, exit codes
checked), then replays the log with covreplay and compares the final maps.

  --build DIR        build tree with the programs (default \$COV_BUILD or $repo/build);
                     each can be overridden: COVSIM, COVNAV, COVMAP, COVPLAN, COVWAIT,
                     COVREPLAY (paths in the environment)
  --url URL          LCM URL (default $url: ttl=0, nothing leaves the host)
  --random-port      use the default group with a port from this shell's PID (so that
                     concurrent runs on one host do not hear each other)
  --config FILE      libcov.toml of the mission (default scripts/live-small.toml)
  --speedup N        simulated seconds per wall-clock second (default $speedup)
  --timeout S        wall-clock limit for the mission (default $timeout)
  --out DIR          keep the outputs here (default: a temporary folder, removed
                     unless --keep): live.lcmlog, live.covmap, replay/, *.log
  --keep             keep the temporary folder
  --require-replay   fail (exit 5) if covreplay is not available
  -h, --help         this help
EOF
}

while [ $# -gt 0 ]; do
    case "$1" in
    --build) build=$2; shift 2 ;;
    --url) url=$2; shift 2 ;;
    --random-port) random_port=1; shift ;;
    --config) config=$2; shift 2 ;;
    --speedup) speedup=$2; shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    --require-replay) require_replay=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "live.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    esac
done
if [ "$random_port" = 1 ]; then
    url="udpm://239.255.76.67:$((20000 + $$ % 20000))?ttl=0"
fi

COVSIM=${COVSIM:-$build/daemons/covsim/covsim}
COVNAV=${COVNAV:-$build/daemons/covnav/covnav}
COVMAP=${COVMAP:-$build/daemons/covmap/covmap}
COVPLAN=${COVPLAN:-$build/daemons/covplan/covplan}
COVWAIT=${COVWAIT:-$build/tools/covwait/covwait}
COVREPLAY=${COVREPLAY:-$build/tools/covreplay/covreplay}
LCM_LOGGER=${LCM_LOGGER:-$(command -v lcm-logger || true)}

for p in "$COVSIM" "$COVNAV" "$COVMAP" "$COVPLAN" "$COVWAIT"; do
    if [ ! -x "$p" ]; then
        echo "live.sh: $p not found: build it (cmake --build $build --target covsim covnav covmap covplan covwait) or pass --build" >&2
        exit 2
    fi
done
if [ -z "$LCM_LOGGER" ] || [ ! -x "$LCM_LOGGER" ]; then
    echo "live.sh: lcm-logger not found (Debian: apt-get install liblcm-bin)" >&2
    exit 2
fi
[ -r "$config" ] || { echo "live.sh: cannot read $config" >&2; exit 2; }

# ---- does multicast work here? (never hang on a host with only loopback) -------
no_multicast() {
    cat >&2 <<EOF
live.sh: UDP multicast LCM does not work on this host ($1).
  LCM's udpm provider needs a route for the multicast group. On a host with only
  loopback, add one (as root):
      ip route add 224.0.0.0/4 dev lo
  (and make sure the interface has the MULTICAST flag: ip link set lo multicast on)
  Nothing was started.
EOF
    exit 4
}
case "$url" in
udpm://*)
    group=${url#udpm://}; group=${group%%[:?]*}
    if command -v ip >/dev/null 2>&1; then
        ip route get "$group" >/dev/null 2>&1 || no_multicast "no route to $group"
    fi ;;
esac
"$COVWAIT" --selftest --lcm-url "$url" --timeout 2 2>/dev/null ||
    no_multicast "a message published on $url did not come back within 2 s"

# ---- outputs -------------------------------------------------------------------
tmp_out=0
if [ -z "$out" ]; then
    out=$(mktemp -d "${TMPDIR:-/tmp}/covlive.XXXXXX") || exit 1
    tmp_out=1
else
    mkdir -p "$out" || exit 1
fi
rm -f "$out/live.lcmlog" "$out/live.covmap" "$out/covmap.checkpoint"

# ---- start (by PID; only what this script started is ever signalled) ----------
declare -A pid=()
order=()
cleanup() {
    for n in "${order[@]}"; do
        p=${pid[$n]:-}
        [ -n "$p" ] && kill -0 "$p" 2>/dev/null && kill -TERM "$p" 2>/dev/null
    done
    wait 2>/dev/null
    if [ "$tmp_out" = 1 ] && [ "$keep" = 0 ]; then rm -rf "$out"; fi
}
trap cleanup EXIT
trap 'echo "live.sh: interrupted" >&2; exit 130' INT TERM

start() {  # name, command...
    local n=$1; shift
    "$@" >"$out/$n.log" 2>&1 &
    pid[$n]=$!
    order+=("$n")
}

stop() {  # name, signal: signal it, wait, check the exit status
    local n=$1 sig=$2 p=${pid[$1]} rc
    kill "-$sig" "$p" 2>/dev/null
    wait "$p"; rc=$?
    pid[$n]=
    if [ "$rc" != 0 ]; then
        echo "live.sh: $n exited with status $rc (log: $out/$n.log)" >&2
        tail -n 5 "$out/$n.log" >&2
        failed=1
    fi
}

echo "live.sh: LCM $url, config $config, speedup ${speedup}x, outputs in $out"
t0=$(date +%s.%N)
start lcm-logger "$LCM_LOGGER" --lcm-url="$url" -q -f "$out/live.lcmlog"
start covmap "$COVMAP" --config "$config" --lcm-url "$url" \
      --checkpoint "$out/covmap.checkpoint" --map-out "$out/live.covmap"
start covnav "$COVNAV" --config "$config" --lcm-url "$url"
start covplan "$COVPLAN" --config "$config" --lcm-url "$url"
sleep 0.3  # let them subscribe before the vehicle starts publishing
start covsim "$COVSIM" --config "$config" --lcm-url "$url" --speedup "$speedup"

failed=0
"$COVWAIT" --lcm-url "$url" --timeout "$timeout" >"$out/covwait.out" 2>"$out/covwait.log"
wait_rc=$?
cat "$out/covwait.log" >&2
if [ "$wait_rc" = 0 ]; then
    echo "live.sh: MISSION $(cat "$out/covwait.out")"
else
    echo "live.sh: the mission did not finish within $timeout s (covwait status $wait_rc)" >&2
    failed=1
fi
t1=$(date +%s.%N)

# ---- stop: producers first, covmap after the last NAV, the logger last --------
stop covsim TERM
stop covplan TERM
stop covnav TERM
sleep 0.2
stop covmap TERM
sleep 0.2
stop lcm-logger INT
grep -h "mission done\|stopped before" "$out/covplan.log" >&2 || true
awk -v a="$t0" -v b="$t1" 'BEGIN { printf "live.sh: live run %.1f s wall\n", b - a }'
[ "$failed" = 0 ] || exit 1
[ -s "$out/live.covmap" ] || { echo "live.sh: covmap wrote no --map-out" >&2; exit 1; }

# ---- replay the log and compare the maps ----------------------------------------
if [ ! -x "$COVREPLAY" ]; then
    echo "live.sh: covreplay not found at $COVREPLAY: replay check SKIPPED" >&2
    [ "$require_replay" = 1 ] && exit 5
    exit 0
fi
if ! "$COVREPLAY" --open-loop --config "$config" --out "$out/replay" --no-log -q \
        "$out/live.lcmlog" >"$out/covreplay.log" 2>&1; then
    echo "live.sh: covreplay failed (log: $out/covreplay.log)" >&2
    tail -n 5 "$out/covreplay.log" >&2
    exit 1
fi
live_sum=$("$COVWAIT" --map-checksum "$out/live.covmap" | cut -d' ' -f1)
replay_sum=$("$COVWAIT" --map-checksum "$out/replay/map.covmap" | cut -d' ' -f1)
if [ -n "$live_sum" ] && [ "$live_sum" = "$replay_sum" ]; then
    echo "live.sh: replayed map == live map (grid crc32 $live_sum)"
    exit 0
fi
echo "live.sh: MAPS DIFFER: live crc32 $live_sum, replay crc32 $replay_sum (kept in $out)" >&2
keep=1
exit 1
