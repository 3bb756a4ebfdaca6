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
# (nothing was started); 5 covreplay missing and --require-replay given;
# 6 the maps differ and the recorded log is missing messages of fixed-rate
# channels (lcm-logger fell behind: LCM 1.3.1 drops what does not fit its
# 30-message queue), so the replay could not equal the live map (after
# --retry-lost-log N reruns).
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
lockstep=0
recover=0
kill_names=
kills=0
kill_seed=1
retry_lost_log=0
orig_args=("$@")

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
  --lockstep         covsim --lockstep: simulated time waits for the planner, so the
                     same seed gives the same mission whatever the wall-clock delays
  --recover          run covmap, covnav and covplan as systemd would (restart 0.2 s
                     after any failure) with --recover-log on the log being recorded
  --kill NAMES       kill -9 these daemons (comma list of covmap, covnav, covplan) at
                     random moments, in turn; implies --recover. Every third kill of
                     covmap is timed to land while it writes its checkpoint
                     (test/live/kill_on_create, given as KILL_ON_CREATE)
  --kills N          number of kills (default 6)
  --kill-seed S      seed of the kill times (default 1)
  --retry-lost-log N run again, up to N times, when the maps differ because the log
                     lost messages (exit 6; see covreplay --info "missing"); a
                     difference with a complete log always fails at once (default 0)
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
    --lockstep) lockstep=1; shift ;;
    --recover) recover=1; shift ;;
    --kill) kill_names=$2; recover=1; [ "$kills" = 0 ] && kills=6; shift 2 ;;
    --kills) kills=$2; shift 2 ;;
    --kill-seed) kill_seed=$2; shift 2 ;;
    --retry-lost-log) retry_lost_log=$2; shift 2 ;;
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
KILL_ON_CREATE=${KILL_ON_CREATE:-$build/test/live/kill_on_create}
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
rm -f "$out/live.lcmlog" "$out/live.covmap" "$out/covmap.checkpoint" "$out/kills.log"
for n in $(echo "$kill_names" | tr ',' ' '); do
    case "$n" in covmap|covnav|covplan) ;; *)
        echo "live.sh: --kill '$n': only covmap, covnav and covplan can be killed" >&2; exit 2 ;;
    esac
done
if [ -n "$kill_names" ] && [ ! -x "$KILL_ON_CREATE" ]; then
    echo "live.sh: --kill needs $KILL_ON_CREATE (build target kill_on_create)" >&2; exit 2
fi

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

supervise() {  # name, command...: restart after any failure, as systemd Restart=on-failure
    local n=$1; shift
    local child=0 rc r2 restarts=0 stopping=0
    trap 'stopping=1; [ "$child" != 0 ] && kill -TERM "$child" 2>/dev/null' TERM
    while :; do
        "$@" &
        child=$!
        echo "$child" >"$out/$n.pid"
        while :; do
            wait "$child"; rc=$?
            # > 128: the child died of a signal, or our TERM trap interrupted wait
            [ "$rc" -gt 128 ] && kill -0 "$child" 2>/dev/null && continue
            if [ "$rc" -gt 128 ]; then  # its real status, if bash kept it
                wait "$child" 2>/dev/null; r2=$?
                [ "$r2" != 127 ] && rc=$r2
            fi
            break
        done
        if [ "$stopping" = 1 ] || [ "$rc" = 0 ]; then exit "$rc"; fi
        restarts=$((restarts + 1))
        echo "supervise: $n exited with status $rc: restart $restarts in 0.2 s" >&2
        sleep 0.2
    done
}

killer() {  # kill -9 the daemons of --kill in turn at random moments
    local i=0 n p names
    read -r -a names <<<"$(echo "$kill_names" | tr ',' ' ')"
    RANDOM=$kill_seed
    sleep 8  # past the start-up (covplan's first decision waits 5 s for NAV)
    while [ "$i" -lt "$kills" ]; do
        n=${names[$((i % ${#names[@]}))]}
        sleep "$(awk -v r=$RANDOM 'BEGIN { printf "%.2f", 0.8 + 2.4 * r / 32767 }')"
        p=$(cat "$out/$n.pid" 2>/dev/null) || continue
        kill -0 "$p" 2>/dev/null || continue
        if [ "$n" = covmap ] && [ $((i / ${#names[@]} % 3)) = 2 ]; then
            if "$KILL_ON_CREATE" "$out/covmap.checkpoint.tmp" "$p" 30 >>"$out/kills.log"; then
                i=$((i + 1))
            fi
            continue
        fi
        kill -KILL "$p" 2>/dev/null && echo "killed $p ($n)" >>"$out/kills.log" && i=$((i + 1))
    done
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
# The log is what replay and --recover-log rebuild from: lcm-logger runs at a
# higher priority where this user may raise one (root), as on a vehicle, so
# that it is scheduled before its 30-message queue overflows.
logger_nice=()
# (GNU nice runs the command even when it may not raise the priority: compare)
[ "$(nice -n -10 nice 2>/dev/null)" -lt "$(nice)" ] 2>/dev/null && logger_nice=(nice -n -10)
start lcm-logger "${logger_nice[@]}" "$LCM_LOGGER" --lcm-url="$url" -q -f "$out/live.lcmlog"
sv=()
rec=()
if [ "$recover" = 1 ]; then
    rec=(--recover-log "$out/live.lcmlog")
    sleep 0.2  # the logger's file exists before the daemons look for it
fi
for n in covmap covnav covplan; do
    [ "$recover" = 1 ] && sv=(supervise "$n")
    case $n in
    covmap) start covmap "${sv[@]}" "$COVMAP" --config "$config" --lcm-url "$url" \
                --checkpoint "$out/covmap.checkpoint" --map-out "$out/live.covmap" "${rec[@]}" ;;
    covnav) start covnav "${sv[@]}" "$COVNAV" --config "$config" --lcm-url "$url" "${rec[@]}" ;;
    covplan) start covplan "${sv[@]}" "$COVPLAN" --config "$config" --lcm-url "$url" "${rec[@]}" ;;
    esac
done
sleep 0.3  # let them subscribe before the vehicle starts publishing
lock=()
[ "$lockstep" = 1 ] && lock=(--lockstep)
start covsim "$COVSIM" --config "$config" --lcm-url "$url" --speedup "$speedup" "${lock[@]}"
if [ -n "$kill_names" ] && [ "$kills" -gt 0 ]; then
    start killer killer
fi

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
if [ -n "${pid[killer]:-}" ]; then
    kill -TERM "${pid[killer]}" 2>/dev/null; wait "${pid[killer]}" 2>/dev/null; pid[killer]=
    pkill -KILL -f "$KILL_ON_CREATE $out/" 2>/dev/null || true
    echo "live.sh: $(grep -c . "$out/kills.log" 2>/dev/null) kills" \
         "($(grep -c 'during the write' "$out/kills.log" 2>/dev/null) during a checkpoint write);" \
         "starts with --recover-log (covmap covnav covplan):" \
         "$(grep -h -c 'recovery from' "$out"/cov{map,nav,plan}.log 2>/dev/null | paste -sd' ')"
    grep -h "NOT EXACT" "$out"/cov{map,nav,plan}.log >&2 && failed=1
fi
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
    echo "$live_sum" >"$out/live.crc32"
    exit 0
fi
echo "live.sh: MAPS DIFFER: live crc32 $live_sum, replay crc32 $replay_sum (kept in $out)" >&2
keep=1
# Is the log complete? covsim publishes HEADING, TRUTH and DVL at fixed rates
# of message time, covnav NAV: a gap in one of them is a lost message.
"$COVREPLAY" --info "$out/live.lcmlog" >"$out/info.txt" 2>&1
missing=$(sed -n 's/^fixed-rate channels: \([0-9]*\) messages missing.*/\1/p' "$out/info.txt")
if [ -n "$missing" ] && [ "$missing" -gt 0 ]; then
    echo "live.sh: the recorded log is missing $missing messages of fixed-rate channels" \
         "(lcm-logger fell behind), so its replay cannot equal the live map:" >&2
    awk 'NR == 2 || (NR > 2 && $6 ~ /^[0-9]+$/ && $6 > 0)' "$out/info.txt" >&2
    if [ "$retry_lost_log" -gt 0 ]; then
        echo "live.sh: running the mission again (--retry-lost-log: $((retry_lost_log - 1)) more after this one)" >&2
        mv "$out/live.lcmlog" "$out/lost.lcmlog"
        trap - EXIT
        exec bash "${BASH_SOURCE[0]}" "${orig_args[@]}" --retry-lost-log $((retry_lost_log - 1))
    fi
    exit 6
fi
exit 1
