#!/usr/bin/env bash
# scripts/multihost-demo.sh: a render spread over four "hosts" (issue 7
# item 6). Each host is a network namespace: the server's holds a bridge
# at 10.77.0.1/24 and each of three workers reaches it through its own veth
# pair (10.77.0.11-13). The server ships the scene as a bundle, the workers
# render windows of it (--strategy window), and the script checks that
#   1. the 3-worker image equals the single-process render exactly, and
#   2. with one worker killed (kill -9) mid-render, the image is still
#      complete and equal,
# then prints the wall times. Exits non-zero on any failure; the
# namespaces, processes and files it made are removed on exit.
#
# Needs root and `ip netns`. `scripts/multihost-demo.sh --probe` only
# says whether this machine can run it (exit 0) or why not (exit 3).
#
# Environment: RENDER (the binary; default target/debug/render, built if
# absent), RES (image size, default 1024: with the debug binary each
# worker then renders for a few tenths of a second, enough to be killed
# half-way; at 128 a worker is done in a few hundredths), WINDOWS
# (default 64), KEEP=1 (keep the work directory).
set -euo pipefail
cd "$(dirname "$0")/.."

RES=${RES:-1024}
WINDOWS=${WINDOWS:-64}
SCENE=scenes/cornell/cornell.rad
VIEW=scenes/cornell/front.vf
# -ps 1 traces every pixel, so the window layout cannot change the image
# and the reference is the plain sequential render.
OPTS=(-ab 0 -ps 1 -x "$RES" -y "$RES")
NET=10.77.0
TAG="rfd$$"
SRV="$TAG-srv"
WORKERS=(1 2 3)

fail() { echo "multihost-demo: FAIL: $*" >&2; exit 1; }
# The last lines of the logs of run $1, for a failure message.
logs() {
  local f
  for f in "$WORK/$1"-*.log; do
    [ -f "$f" ] && printf '\n--- %s\n%s' "$(basename "$f")" "$(tail -n 15 "$f")"
  done
}
say() { echo "multihost-demo: $*"; }

probe() {
  [ "$(id -u)" = 0 ] || { echo "not root"; return 3; }
  command -v ip > /dev/null || { echo "no ip command (iproute2)"; return 3; }
  local ns="$TAG-probe" err
  if ! err=$(ip netns add "$ns" 2>&1); then
    echo "ip netns add failed: $err"
    return 3
  fi
  if ! err=$(ip -n "$ns" link add p0 type veth peer name p1 2>&1); then
    ip netns del "$ns" 2> /dev/null || true
    echo "veth pairs cannot be made: $err"
    return 3
  fi
  ip netns del "$ns"
}

if [ "${1:-}" = --probe ]; then
  probe
  exit $?
fi
why=$(probe) || fail "cannot run here: $why"

RENDER=${RENDER:-target/debug/render}
if [ ! -x "$RENDER" ]; then
  say "building $RENDER"
  cargo build --bin render
fi
RENDER=$(realpath "$RENDER")
WORK=$(mktemp -d /tmp/multihost-demo.XXXXXX)
PIDS=()
NSS=()

cleanup() {
  local pid ns
  for pid in "${PIDS[@]}"; do kill -9 "$pid" 2> /dev/null || true; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2> /dev/null || true; done
  for ns in "${NSS[@]}"; do ip netns del "$ns" 2> /dev/null || true; done
  if [ "${KEEP:-0}" = 1 ]; then say "work directory kept: $WORK"; else rm -rf "$WORK"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- the network: a bridge in the server's namespace, a veth per worker ---
ip netns add "$SRV"
NSS+=("$SRV")
ip -n "$SRV" link set lo up
ip -n "$SRV" link add br0 type bridge
ip -n "$SRV" addr add "$NET.1/24" dev br0
ip -n "$SRV" link set br0 up
for i in "${WORKERS[@]}"; do
  ns="$TAG-w$i"
  ip netns add "$ns"
  NSS+=("$ns")
  ip -n "$ns" link set lo up
  ip -n "$SRV" link add "port$i" type veth peer name eth0 netns "$ns"
  ip -n "$SRV" link set "port$i" master br0 up
  ip -n "$ns" addr add "$NET.1$i/24" dev eth0
  ip -n "$ns" link set eth0 up
done
for i in "${WORKERS[@]}"; do
  ip -n "$TAG-w$i" route get "$NET.1" > /dev/null ||
    fail "worker namespace $i has no route to the server at $NET.1"
done
say "namespaces: $SRV and ${#WORKERS[@]} workers on $NET.0/24"

# Admission secret: the listen address is not loopback.
RADFARM_TOKEN=$(od -An -N32 -tx1 /dev/urandom | tr -d ' \n')
export RADFARM_TOKEN

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }

# The single-process reference.
t0=$(now)
"$RENDER" "${OPTS[@]}" "$SCENE" -vf "$VIEW" -o "$WORK/single.hdr" 2> "$WORK/single.log" ||
  fail "single-process render failed: $(cat "$WORK/single.log")"
T_SINGLE=$(elapsed "$t0" "$(now)")
say "single-process render: ${T_SINGLE} s"

# The address the server printed (`listening on ADDR:PORT`), waiting for
# it up to 60 s while the server is alive.
listen_addr() {
  local log=$1 pid=$2 addr
  for _ in $(seq 600); do
    addr=$(sed -n 's/.*listening on \([0-9.]*:[0-9]*\).*/\1/p' "$log" | head -n 1)
    if [ -n "$addr" ]; then echo "$addr"; return 0; fi
    kill -0 "$pid" 2> /dev/null || return 1
    sleep 0.1
  done
  return 1
}

# CPU time (user + system, in clock ticks) a process has used so far,
# or nothing if it is gone.
cpu_ticks() {
  local stat
  stat=$(cat "/proc/$1/stat" 2> /dev/null) || return 0
  # Fields after the command name, which is in parentheses.
  echo "${stat##*) }" | awk '{ print $12 + $13 }'
}

# One distributed render: name, then the index of a worker to kill -9 once
# it has used `at` clock ticks of CPU (or 0 0). Sets T_RUN, the wall time,
# and TICKS[i], the CPU each worker had used when last seen.
run() {
  local name=$1 victim=$2 at=$3 log="$WORK/$1-server.log" out="$WORK/$1.hdr"
  local server addr i t0 status=0 ticks killed=0 wpid=()
  TICKS=()
  : > "$log"
  t0=$(now)
  ip netns exec "$SRV" timeout 150 "$RENDER" --strategy window --windows "$WINDOWS" \
    --listen "$NET.1:0" --wait-workers ${#WORKERS[@]} --clients 0 \
    "${OPTS[@]}" "$SCENE" -vf "$VIEW" -o "$out" 2> "$log" &
  server=$!
  PIDS+=("$server")
  addr=$(listen_addr "$log" "$server") ||
    fail "$name: the server printed no 'listening on' line$(logs "$name")"
  for i in "${WORKERS[@]}"; do
    ip netns exec "$TAG-w$i" "$RENDER" worker --connect "$addr" --threads 1 \
      --cache "$WORK/cache-w$i" 2> "$WORK/$name-worker$i.log" &
    wpid[i]=$!
    PIDS+=("${wpid[i]}")
    # No "Killed" notice from the shell when it is killed below.
    disown "${wpid[i]}"
    TICKS[i]=0
  done
  # Watch the workers' CPU while the server runs; kill the victim once it
  # has done part of its share, which is mid-render by construction.
  while kill -0 "$server" 2> /dev/null; do
    for i in "${WORKERS[@]}"; do
      [ "$killed" = 1 ] && [ "$i" = "$victim" ] && continue
      ticks=$(cpu_ticks "${wpid[i]}")
      [ -n "$ticks" ] && TICKS[i]=$ticks
    done
    if [ "$victim" != 0 ] && [ "$killed" = 0 ] && [ "${TICKS[victim]}" -ge "$at" ]; then
      kill -9 "${wpid[victim]}" || fail "$name: worker $victim was already gone"
      killed=1
      say "$name: killed worker $victim (pid ${wpid[victim]}) after ${TICKS[victim]} ticks of CPU, at $(elapsed "$t0" "$(now)") s"
    fi
    sleep 0.05
  done
  wait "$server" || status=$?
  T_RUN=$(elapsed "$t0" "$(now)")
  for i in "${WORKERS[@]}"; do kill -9 "${wpid[i]}" 2> /dev/null || true; done
  [ "$status" = 0 ] || fail "$name: server exited with $status$(logs "$name")"
  if [ "$victim" != 0 ] && [ "$killed" = 0 ]; then
    fail "$name: the render ended before worker $victim reached $at ticks; raise RES"
  fi
  [ -s "$out" ] || fail "$name: no image written"
  "$RENDER" compare "$out" "$WORK/single.hdr" --max 0 > "$WORK/$name-compare.txt" 2>&1 ||
    fail "$name: image differs from the single-process render: $(cat "$WORK/$name-compare.txt")"
  grep -q "^max_error 0.000000$" "$WORK/$name-compare.txt" ||
    fail "$name: compare did not report a zero error: $(cat "$WORK/$name-compare.txt")"
}

run three 0 0
T_THREE=$T_RUN
say "3-worker render: ${T_THREE} s, image equal to the single-process one;" \
  "CPU ticks per worker: ${TICKS[*]}"

# Kill worker 2 when it has used half the CPU it needed in the clean run.
AT=$((TICKS[2] / 2))
[ "$AT" -gt 0 ] || fail "worker 2 used no CPU in the clean run$(logs three)"
run kill 2 "$AT"
T_KILL=$T_RUN
say "3 workers, worker 2 killed: ${T_KILL} s, image complete and equal"
grep -ih "lost\|left\|down\|returned\|redo" "$WORK/kill-server.log" | head -n 5 |
  sed 's/^/multihost-demo:   server: /' || true

printf 'multihost-demo: timings (%sx%s, -ab 0 -ps 1, %s windows, %s):\n' \
  "$RES" "$RES" "$WINDOWS" "$(basename "$RENDER")"
printf '  single process      %6.2f s\n' "$T_SINGLE"
printf '  3 workers           %6.2f s\n' "$T_THREE"
printf '  3 workers, 1 killed %6.2f s\n' "$T_KILL"
say "PASS"
