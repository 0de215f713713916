#!/usr/bin/env bash
# The converged references of bench/ambient.sh (issue 4), made larger and
# better than the 256x256 ones: two halves with different --seed at
# 512x512 -ps 1 and far more divisions than any tested setting, each
# box-reduced to 128x128 for every comparison; their difference is the
# reference's own noise. Writes target/bench/ambient/SCENE-ref{1,2,}.hdr,
# which `REUSE_REF=1 bench/ambient.sh` then uses.
#   bench/reference.sh [scene...]        # default: conference cornell
#   REF="-ab 2 -ad 4096 -as 1024 -aa .1 -ar 128" SIZE=512 bench/reference.sh
# The Cornell box's reference is already quiet at 256x256 -ad 1024 (halves
# 1.2% apart), so by default it is made that way; the conference room's at
# the defaults above (512x512, -ad 4096: halves 3.6% apart at 256 -ad 1024).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
eval "$(bash ../shared/tools/radiance-peer target/radiance)"
cargo build --release -q
render=$root/target/release/render
work=$root/target/bench/ambient
mkdir -p "$work"
REF_CONFERENCE=${REF:-"-ab 2 -ad 4096 -as 1024 -aa .1 -ar 128"}
SIZE_CONFERENCE=${SIZE:-512}
REF_CORNELL=${REF:-"-ab 2 -ad 1024 -as 256 -aa .1 -ar 128"}
SIZE_CORNELL=${SIZE:-256}
THREADS=${THREADS:-2}
[ $# -gt 0 ] || set -- conference:overview cornell:front
printf '%-11s %9s %9s %8s  %s\n' scene mean_rel rel_rmse time_s "settings (-lw 1e-4 -ps 1 --threads $THREADS)"
for spec in "$@"; do
  scene=${spec%%:*}; view=${spec##*:}
  case $scene in
    conference) REF=$REF_CONFERENCE SIZE=$SIZE_CONFERENCE ;;
    *) REF=$REF_CORNELL SIZE=$SIZE_CORNELL ;;
  esac
  dir=$root/scenes/$scene
  s=$(date +%s.%N)
  for seed in 1 2; do
    # shellcheck disable=SC2086
    "$render" "$dir/$scene.rad" -lw 1e-4 $REF -x "$SIZE" -y "$SIZE" -ps 1 --seed $seed \
      --threads "$THREADS" -vf "$dir/$view.vf" -o "$work/$scene-ref$seed.hdr"
  done
  e=$(date +%s.%N)
  pcomb -s .5 "$work/$scene-ref1.hdr" -s .5 "$work/$scene-ref2.hdr" > "$work/$scene-ref.hdr"
  "$render" compare "$work/$scene-ref1.hdr" "$work/$scene-ref2.hdr" --reduce 128 > "$work/$scene-halves.txt"
  printf '%-11s %9s %9s %8.1f  %s\n' "$scene" \
    "$(awk '$1 == "mean_rel_error" { print $2 }' "$work/$scene-halves.txt")" \
    "$(awk '$1 == "rel_rmse" { print $2 }' "$work/$scene-halves.txt")" "$(echo "$e - $s" | bc -l)" \
    "$REF -x $SIZE -y $SIZE"
done
