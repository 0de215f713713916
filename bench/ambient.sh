#!/usr/bin/env bash
# The ambient calculation against Radiance's rpict (issue 4):
#   bench/ambient.sh            # prints four tables
# (a) a reference per room (Cornell, conference): radfarm at far higher
#     quality than any tested setting (Cornell: $REF at 256x256; the
#     conference room, which is noisier: $REF_CONFERENCE at
#     ${REF_SIZE_CONFERENCE}x$REF_SIZE_CONFERENCE; both -as 0: super-samples bias), -ps 1, as two halves
#     with different --seed (their difference is the reference's noise),
#     averaged with pcomb; and rpict at the same settings against it.
# (b) speed against error: three settings from draft to high, radfarm
#     --threads 1 and rpict, 256x256 compared after reduction to 128x128
#     with the reference (mean relative error and relative RMSE of luminance).
# (c) the cache pays: conference at -ab 2, rays with the cache vs -aa 0 at
#     the same -ad, with both errors (256x256 -ps 1).
# Every comparison is after box reduction to 128x128.
# (d) threads: --threads 2 against --threads 1, wall time ratio.
# Times in (b) and (d) are medians of $ROUNDS (default 3) interleaved rounds.
# rpict's -lw default is 1e-4 (rpict -defaults), radfarm's 1e-3: every run
# here passes -lw 1e-4 to both. Times include loading (and oconv for rpict).
# The references are made once and cached (lib.sh `reference`, shared with
# bench/run.sh full); BENCH_FRESH_REF=1 makes them again.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
bench_setup ambient release

REF=${REF:-"-ab 2 -ad 2048 -as 0 -aa .1 -ar 128"}
REF_CONFERENCE=${REF_CONFERENCE:-"-ab 2 -ad 8192 -as 0 -aa .1 -ar 128"}
REF_SIZE_CONFERENCE=${REF_SIZE_CONFERENCE:-256}
ROUNDS=${ROUNDS:-3}
SETTINGS=("-ab 1 -ad 128 -as 32 -aa .3" "-ab 2 -ad 256 -as 64 -aa .2" "-ab 2 -ad 512 -as 128 -aa .15")
scenes=(cornell:front conference:overview)
fig() { figure "$@"; }
cmp() { compare_ref "$@"; }
rays() { json_get "$1" "rays.$2"; }

echo "(a) references: cornell $REF -x 256 -y 256, conference $REF_CONFERENCE -x $REF_SIZE_CONFERENCE -y $REF_SIZE_CONFERENCE; -ps 1 (radfarm halves on one thread each, both at once)"
printf '%-11s %-28s %9s %9s %8s\n' scene comparison mean_rel rel_rmse time_s
declare -A ref
for spec in "${scenes[@]}"; do
  scene=${spec%%:*}; view=${spec##*:}
  case $scene in
    conference) r="$REF_CONFERENCE -x $REF_SIZE_CONFERENCE -y $REF_SIZE_CONFERENCE" ;;
    *) r="$REF -x 256 -y 256" ;;
  esac
  ref[$scene]=$(reference "$scene" "$view" "$r -ps 1")
  d=$(dirname "${ref[$scene]}")
  read -r t1 t2 tr < "$d/times.txt"
  printf '%-11s %-28s %9s %9s %8.1f\n' "$scene" "half seed 1 vs half seed 2" \
    "$(fig "$d/halves.txt" mean_rel_error)" "$(fig "$d/halves.txt" rel_rmse)" \
    "$(echo "$t1 + $t2" | bc -l)"
  printf '%-11s %-28s %9s %9s %8.1f\n' "$scene" "rpict ref vs radfarm ref" \
    "$(fig "$d/rpict.txt" mean_rel_error)" "$(fig "$d/rpict.txt" rel_rmse)" "$tr"
done

echo
echo "(b) speed against error: 256x256 -ps 4 (rpict's default), single thread, vs the reference; wall times are medians of $ROUNDS interleaved rounds"
printf '%-11s %-30s %8s %8s %8s %8s %8s %8s %6s\n' scene setting t_ours t_rpict \
  mre_ours mre_rp rmse_our rmse_rp ratio
for spec in "${scenes[@]}"; do
  scene=${spec%%:*}; view=${spec##*:}
  for k in "${!SETTINGS[@]}"; do
    set_=${SETTINGS[$k]}
    to=(); tp=()
    for _ in $(seq "$ROUNDS"); do
      to+=("$(ours "$scene" "$view" "$work/$scene-s$k.hdr" $set_ -x 256 -y 256 --threads 1)")
      tp+=("$(theirs "$scene" "$view" "$work/$scene-s$k-rpict.hdr" $set_ -x 256 -y 256)")
    done
    to=$(median "${to[@]}"); tp=$(median "${tp[@]}")
    cmp "$work/$scene-s$k.hdr" "${ref[$scene]}" "$work/$scene-s$k.txt"
    cmp "$work/$scene-s$k-rpict.hdr" "${ref[$scene]}" "$work/$scene-s$k-rpict.txt"
    printf '%-11s %-30s %8.2f %8.2f %8s %8s %8s %8s %6.2f\n' "$scene" "$set_" "$to" "$tp" \
      "$(fig "$work/$scene-s$k.txt" mean_rel_error)" "$(fig "$work/$scene-s$k-rpict.txt" mean_rel_error)" \
      "$(fig "$work/$scene-s$k.txt" rel_rmse)" "$(fig "$work/$scene-s$k-rpict.txt" rel_rmse)" \
      "$(echo "$to / $tp" | bc -l)"
  done
done

echo
echo "(c) the cache pays: conference, -ab 2 -ad 32 -as 8, 256x256 -ps 1, single thread"
printf '%-22s %12s %12s %8s %9s %9s\n' run rays_total rays_ambient time_s mean_rel rel_rmse
for aa in .2 0; do
  t=$(ours conference overview "$work/cache-aa$aa.hdr" -ab 2 -ad 32 -as 8 -aa $aa -x 256 -y 256 -ps 1 --threads 1)
  cmp "$work/cache-aa$aa.hdr" "${ref[conference]}" "$work/cache-aa$aa.txt"
  printf '%-22s %12s %12s %8.2f %9s %9s\n' "-aa $aa" "$(rays "$work/cache-aa$aa.json" total)" \
    "$(rays "$work/cache-aa$aa.json" ambient)" "$t" \
    "$(fig "$work/cache-aa$aa.txt" mean_rel_error)" "$(fig "$work/cache-aa$aa.txt" rel_rmse)"
done

echo
set_=${SETTINGS[1]}
echo "(d) threads: conference, $set_, 256x256"
t1=(); t2=()
for _ in $(seq "$ROUNDS"); do
  t1+=("$(ours conference overview "$work/thr1.hdr" $set_ -x 256 -y 256 --threads 1)")
  t2+=("$(ours conference overview "$work/thr2.hdr" $set_ -x 256 -y 256 --threads 2)")
done
printf 'threads 1 %s, median %.2f s\nthreads 2 %s, median %.2f s\nratio 1/2 %8.2f (load average %s)\n' \
  "${t1[*]}" "$(median "${t1[@]}")" "${t2[*]}" "$(median "${t2[@]}")" \
  "$(echo "$(median "${t1[@]}") / $(median "${t2[@]}")" | bc -l)" "$(cut -d' ' -f1-3 /proc/loadavg)"
