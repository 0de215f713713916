#!/usr/bin/env bash
# Adaptive pixel sampling against rpict (issue 5):
#   bench/rpict-ps4.sh            # prints a table
# For the Cornell room (front) and the conference room (overview), rpict
# and radfarm at -ab 0 -ps 4 -pt .05 -pj 0 -ss 0 -dj 0, 256x256 (fitted to
# the view), compared after box reduction to 128: mean relative error of
# luminance (target <= 1%) and relative RMSE (target <= 10%); rpict's total
# ray count (its -t report), ours (--stats) and our primary rays. For scale,
# the same figures of rpict's own -ps 4 image against its -ps 1 image.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
bench_setup rpict-ps4

opts="-ab 0 -ps 4 -pt .05 -pj 0 -ss 0 -dj 0"
ps1="-ab 0 -ps 1 -pj 0 -ss 0 -dj 0"
echo "options: $opts, 256x256, compared at --reduce 128"
printf '%-11s %9s %9s %11s %11s %11s %14s %14s\n' scene mean_rel rel_rmse \
  rpict_rays our_rays our_primary "rpict1 mean" "rpict1 rmse"
for spec in cornell:front conference:overview; do
  scene=${spec%%:*}; view=${spec##*:}
  dir=$root/scenes/$scene
  out=$work/$scene
  rp_rays=$(rpict_image "$scene" "$view" "$out-rpict.hdr" "$opts" -x 256 -y 256)
  rpict_image "$scene" "$view" "$out-rpict-ps1.hdr" "$ps1" -x 256 -y 256 > /dev/null
  # shellcheck disable=SC2086
  "$render" "$dir/$scene.rad" $opts -vf "$dir/$view.vf" -x 256 -y 256 \
    -o "$out-radfarm.hdr" --stats "$out.json"
  "$render" compare "$out-radfarm.hdr" "$out-rpict.hdr" --reduce 128 > "$out.txt" || true
  "$render" compare "$out-rpict.hdr" "$out-rpict-ps1.hdr" --reduce 128 > "$out-ps1.txt" || true
  printf '%-11s %9s %9s %11s %11s %11s %14s %14s\n' "$scene" \
    "$(figure "$out.txt" mean_rel_error)" "$(figure "$out.txt" rel_rmse)" \
    "$rp_rays" "$(json_get "$out.json" rays.total)" "$(json_get "$out.json" rays.primary)" \
    "$(figure "$out-ps1.txt" mean_rel_error)" "$(figure "$out-ps1.txt" rel_rmse)"
done
