#!/usr/bin/env bash
# The ambient calculation against Radiance's rpict (issue 4):
#   bench/ambient.sh            # prints four tables
# (a) a reference per room (Cornell, conference): radfarm at far higher
#     quality than any tested setting, 512x512 -ps 1, as two halves with
#     different --seed (their difference is the reference's noise),
#     averaged with pcomb (bench/reference.sh makes them); with RPICT_REF=1
#     rpict's own reference against it.
# (b) speed against error: three settings from draft to high, radfarm
#     --threads 1 and rpict, 256x256 compared after reduction to 128x128
#     with the reference (mean relative error and relative RMSE of luminance).
# (c) the cache pays: conference at -ab 2, rays with the cache vs -aa 0 at
#     the same -ad, with both errors (256x256 -ps 1).
# Every comparison is after box reduction to 128x128.
# (d) threads: --threads 2 against --threads 1, wall time ratio.
# rpict's -lw default is 1e-4 (rpict -defaults), radfarm's 1e-3: every run
# here passes -lw 1e-4 to both. Times include loading (and oconv for rpict).
# REUSE_REF=1 keeps the references of an earlier run (target/bench/ambient).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
eval "$(bash ../shared/tools/radiance-peer target/radiance)"
cargo build --release -q
render=${RENDER:-$root/target/release/render}
work=$root/target/bench/ambient
mkdir -p "$work"

SETTINGS=("-ab 1 -ad 128 -as 32 -aa .3" "-ab 2 -ad 256 -as 64 -aa .2" "-ab 2 -ad 512 -as 128 -aa .15")
common="-lw 1e-4"
scenes=(cornell:front conference:overview)

now() { date +%s.%N; }
# fig FILE KEY: a figure of a `render compare` output.
fig() { awk -v k="$2" '$1 == k { print $2 }' "$1"; }
# cmp TEST REF OUT: compare after box reduction to 128x128.
cmp() { "$render" compare "$1" "$2" --reduce 128 > "$3"; }
# ours SCENE VIEW OUT.hdr OPTIONS...: radfarm, prints the wall time.
ours() {
  local scene=$1 view=$2 out=$3; shift 3
  local dir=$root/scenes/$scene s e
  s=$(now)
  "$render" "$dir/$scene.rad" $common "$@" -vf "$dir/$view.vf" -o "$out" --stats "${out%.hdr}.json"
  e=$(now); echo "$e - $s" | bc -l
}
# theirs SCENE VIEW OUT.hdr OPTIONS...: oconv + rpict, prints the wall time.
theirs() {
  local scene=$1 view=$2 out=$3; shift 3
  local dir=$root/scenes/$scene s e
  s=$(now)
  (cd "$dir" && oconv "$scene.rad" > "$work/$scene.oct" &&
    rpict $common "$@" -vf "$view.vf" "$work/$scene.oct" > "$out")
  e=$(now); echo "$e - $s" | bc -l
}
rays() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['rays'][sys.argv[2]])" "$1" "$2"; }

# (a) comes from bench/reference.sh (512x512 halves, box-reduced to 128).
# RPICT_REF=1 also renders rpict's reference ($RPICT_REF_OPTS, 256x256
# -ps 1) and compares it with ours. SECTIONS=b (or any of abcd) runs fewer.
SECTIONS=${SECTIONS:-abcd}
RPICT_REF_OPTS=${RPICT_REF_OPTS:-"-ab 2 -ad 1024 -as 256 -aa .1 -ar 128"}
if [[ $SECTIONS == *a* ]]; then
  if [ "${REUSE_REF:-0}" != 1 ] || [ ! -f "$work/conference-ref.hdr" ]; then
    bash "$root/bench/reference.sh"
  fi
  echo "(a) references (bench/reference.sh), halves after reduction to 128x128"
  printf '%-11s %-28s %9s %9s %8s\n' scene comparison mean_rel rel_rmse time_s
  for spec in "${scenes[@]}"; do
    scene=${spec%%:*}; view=${spec##*:}
    f=$work/$scene-halves.txt
    printf '%-11s %-28s %9s %9s %8s\n' "$scene" "half seed 1 vs half seed 2" \
      "$(fig "$f" mean_rel_error)" "$(fig "$f" rel_rmse)" "-"
    if [ "${RPICT_REF:-0}" = 1 ]; then
      # shellcheck disable=SC2086
      tr=$(theirs "$scene" "$view" "$work/$scene-ref-rpict.hdr" $RPICT_REF_OPTS -x 256 -y 256 -ps 1)
      cmp "$work/$scene-ref-rpict.hdr" "$work/$scene-ref.hdr" "$work/$scene-refrpict.txt"
      printf '%-11s %-28s %9s %9s %8.1f\n' "$scene" "rpict ref vs radfarm ref" \
        "$(fig "$work/$scene-refrpict.txt" mean_rel_error)" \
        "$(fig "$work/$scene-refrpict.txt" rel_rmse)" "$tr"
    fi
  done
fi

[[ $SECTIONS == *b* ]] && {
echo
echo "(b) speed against error: 256x256 -ps 4 (rpict's default), single thread, vs the reference"
printf '%-11s %-30s %8s %8s %8s %8s %8s %8s %6s\n' scene setting t_ours t_rpict \
  mre_ours mre_rp rmse_our rmse_rp ratio
for spec in "${scenes[@]}"; do
  scene=${spec%%:*}; view=${spec##*:}
  for k in "${!SETTINGS[@]}"; do
    set_=${SETTINGS[$k]}
    to=$(ours "$scene" "$view" "$work/$scene-s$k.hdr" $set_ -x 256 -y 256 --threads 1)
    tp=$(theirs "$scene" "$view" "$work/$scene-s$k-rpict.hdr" $set_ -x 256 -y 256)
    cmp "$work/$scene-s$k.hdr" "$work/$scene-ref.hdr" "$work/$scene-s$k.txt"
    cmp "$work/$scene-s$k-rpict.hdr" "$work/$scene-ref.hdr" "$work/$scene-s$k-rpict.txt"
    printf '%-11s %-30s %8.2f %8.2f %8s %8s %8s %8s %6.2f\n' "$scene" "$set_" "$to" "$tp" \
      "$(fig "$work/$scene-s$k.txt" mean_rel_error)" "$(fig "$work/$scene-s$k-rpict.txt" mean_rel_error)" \
      "$(fig "$work/$scene-s$k.txt" rel_rmse)" "$(fig "$work/$scene-s$k-rpict.txt" rel_rmse)" \
      "$(echo "$to / $tp" | bc -l)"
  done
done

}
[[ $SECTIONS == *c* ]] && {
echo
echo "(c) the cache pays: conference, -ab 2 -ad 32 -as 8, 256x256 -ps 1, single thread"
printf '%-22s %12s %12s %8s %9s %9s\n' run rays_total rays_ambient time_s mean_rel rel_rmse
for aa in .2 0; do
  t=$(ours conference overview "$work/cache-aa$aa.hdr" -ab 2 -ad 32 -as 8 -aa $aa -x 256 -y 256 -ps 1 --threads 1)
  cmp "$work/cache-aa$aa.hdr" "$work/conference-ref.hdr" "$work/cache-aa$aa.txt"
  printf '%-22s %12s %12s %8.2f %9s %9s\n' "-aa $aa" "$(rays "$work/cache-aa$aa.json" total)" \
    "$(rays "$work/cache-aa$aa.json" ambient)" "$t" \
    "$(fig "$work/cache-aa$aa.txt" mean_rel_error)" "$(fig "$work/cache-aa$aa.txt" rel_rmse)"
done

}
[[ $SECTIONS == *d* ]] && {
echo
set_=${SETTINGS[1]}
echo "(d) threads: conference, $set_, 256x256"
t1=$(ours conference overview "$work/thr1.hdr" $set_ -x 256 -y 256 --threads 1)
t2=$(ours conference overview "$work/thr2.hdr" $set_ -x 256 -y 256 --threads 2)
printf 'threads 1 %8.2f s\nthreads 2 %8.2f s\nratio 1/2 %8.2f (load average %s)\n' "$t1" "$t2" \
  "$(echo "$t1 / $t2" | bc -l)" "$(cut -d' ' -f1-3 /proc/loadavg)"
}
true
