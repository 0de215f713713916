#!/usr/bin/env bash
# Agreement with Radiance and speed against it, at -ab 0 (issue 3):
#   bench/rpict-compare.sh            # prints a table
# For the Cornell and conference rooms: rpict and radfarm at
# -ab 0 -ps 1 -pj 0 -ss 0 -dj 0 (deterministic in both), 256x256, compared
# after box reduction to 128x128; the same at rpict's default -pj and -ss;
# then single-thread speed on the conference room at 512x512 (rpict's time
# includes oconv, ours includes loading).
set -euo pipefail
. "$(dirname "$0")/lib.sh"
bench_setup rpict-compare release

det="-ab 0 -ps 1 -pj 0 -ss 0 -dj 0"
dflt="-ab 0"
printf '%-11s %-26s %10s %10s %10s\n' scene options rel_rmse mean_rel bias
for spec in cornell:front conference:overview; do
  scene=${spec%%:*}; view=${spec##*:}
  dir=$root/scenes/$scene
  (cd "$dir" && oconv "$scene.rad" > "$work/$scene.oct")
  for opts in "$det" "$dflt"; do
    tag=$(echo "$opts" | tr -d ' -')
    (cd "$dir" && rpict $opts -vf "$view.vf" -x 256 -y 256 "$work/$scene.oct" > "$work/$scene-$tag-rpict.hdr")
    "$render" "$dir/$scene.rad" $opts -vf "$dir/$view.vf" -x 256 -y 256 -o "$work/$scene-$tag-radfarm.hdr"
    "$render" compare "$work/$scene-$tag-radfarm.hdr" "$work/$scene-$tag-rpict.hdr" --reduce 128 \
      > "$work/$scene-$tag.txt"
    fig() { figure "$work/$scene-$tag.txt" "$1"; }
    printf '%-11s %-26s %10s %10s %10s\n' "$scene" "$opts" "$(fig rel_rmse)" "$(fig mean_rel_error)" "$(fig bias)"
  done
done

echo
echo "speed: conference room, $det, 512x512, single thread, median of 3"
dir=$root/scenes/conference
t_rpict=(); t_ours=()
for i in 1 2 3; do
  s=$(date +%s.%N)
  (cd "$dir" && oconv conference.rad > "$work/speed.oct" && rpict $det -vf overview.vf -x 512 -y 512 "$work/speed.oct" > "$work/speed-rpict.hdr")
  e=$(date +%s.%N); t_rpict+=("$(echo "$e - $s" | bc -l)")
  s=$(date +%s.%N)
  "$render" "$dir/conference.rad" $det -vf "$dir/overview.vf" -x 512 -y 512 --threads 1 -o "$work/speed-radfarm.hdr" --stats "$work/speed.json"
  e=$(date +%s.%N); t_ours+=("$(echo "$e - $s" | bc -l)")
done
med() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
mr=$(med "${t_rpict[@]}"); mo=$(med "${t_ours[@]}")
rays=$(json_get "$work/speed.json" rays.total)
printf 'rpict   %8.3f s\nradfarm %8.3f s  (%s rays, %.0f rays/s)\nratio radfarm/rpict %.3f\n' \
  "$mr" "$mo" "$rays" "$(echo "$rays / $mo" | bc -l)" "$(echo "$mo / $mr" | bc -l)"
