#!/usr/bin/env bash
# Sharing the ambient cache between local clients (issue 6): total rays and
# wall time of `--clients 4` with --ambient-share on and off, for window
# (64, 1024, 4096 served backward, the default; 1024 and 4096 also in random
# order), static and scanbar, against the sequential render (the floor
# sharing can reach); runs interleaved on/off.
#   bench/share.sh                 # -ab 1, 256x256 (fitted 256x176)
#   AB=2 SIZE=512 bench/share.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cargo build --release -q
render=$root/target/release/render
work=$root/target/bench/share
mkdir -p "$work"
AB=${AB:-1}
SIZE=${SIZE:-256}
CLIENTS=${CLIENTS:-4}
scene=scenes/conference
opts=(-ab "$AB" -x "$SIZE" -y "$SIZE" -vf "$scene/overview.vf")
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['rays']['total'], d['rays']['ambient'], d['rays']['shadow'], '%.2f' % d['wall_s'])" "$1"; }
run() { # NAME ARGS...
  local name=$1; shift
  "$render" "$scene/conference.rad" "${opts[@]}" "$@" -o "$work/$name.hdr" --stats "$work/$name.json"
  printf '%-26s %s\n' "$name" "$(json "$work/$name.json")"
}
echo "conference overview -ab $AB ${SIZE}x$SIZE, $CLIENTS clients: rays_total rays_ambient rays_shadow wall_s"
run sequential --threads 1
for s in window:64 window:1024 window:4096 window:1024:random window:4096:random static scanbar; do
  IFS=: read -r strat n order <<< "$s"
  args=(--strategy "$strat" --clients "$CLIENTS")
  [ "$strat" = window ] && args+=(--windows "$n" --order "${order:-backward}")
  for sh in on off; do
    run "${s//:/-}-$sh" "${args[@]}" --ambient-share "$sh"
  done
done
# The share of rays saved, 1 - on/off, per strategy.
for s in window-64 window-1024 window-4096 window-1024-random window-4096-random static scanbar; do
  python3 -c "import json,sys
on, off = (json.load(open(f))['rays']['total'] for f in sys.argv[2:])
print(f'{sys.argv[1]:<26} {100 * (1 - on / off):.1f}% fewer rays with sharing')" \
    "$s" "$work/$s-on.json" "$work/$s-off.json"
done
