#!/usr/bin/env bash
# Speed against error of the ambient calculation, radfarm against rpict
# (issue 4's "Must show"), on a shared machine: CPU time (user+sys) of
# single-thread runs, medians of $ROUNDS runs interleaved radfarm / rpict
# (and a second radfarm binary $BASE if given, e.g. the main branch's, so
# that old and new are timed in the same run), errors against the quiet
# references after box reduction to 128x128: lib.sh's cached `reference`
# at bench/run.sh full's settings (Cornell -ab 2 -ad 2048, the conference
# room -ab 2 -ad 8192; both -as 0 -aa .1 -ar 128 -ps 1 at 256x256, so the
# cache is shared with it), made on first use.
#   bench/ambient-cpu.sh                 # prints the table
#   BASE=/path/to/old/render ROUNDS=3 bench/ambient-cpu.sh
# Every run: 256x256, -ps 4 (rpict's default), -lw 1e-4 on both sides
# (rpict's default; radfarm's is 1e-3); radfarm --threads 1 at the default
# --seed 0 (the references' halves are seeds 1 and 2: a render with seed 1
# shares half 1's random numbers, pixel jitter included, and came out 18%
# closer to the reference than independent ones at Cornell -ad 512); rpict after oconv
# (oconv not timed). Images are deterministic, so the errors
# are those of the last round.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
bench_setup ambient release
ROUNDS=${ROUNDS:-3}
BASE=${BASE:-}
SETTINGS=("-ab 1 -ad 128 -as 32 -aa .3" "-ab 2 -ad 256 -as 64 -aa .2" "-ab 2 -ad 512 -as 128 -aa .15")
out=$work/cpu
mkdir -p "$out"
# cpu OUT CMD...: runs CMD, prints its user+sys seconds.
cpu() {
  local t=$1; shift
  /usr/bin/time -f '%U %S' -o "$t" "$@"
  awk '{ printf "%.2f\n", $1 + $2 }' "$t"
}
err() { "$render" compare "$1" "$2" --reduce 128 > "$3"; }
printf '%-11s %-28s %8s %8s %8s %8s %8s %8s %8s %6s %6s\n' scene setting \
  cpu_base cpu_new cpu_rp mre_base mre_new mre_rp rmse_new rmse_rp r_new
for spec in cornell:front conference:overview; do
  scene=${spec%%:*}; view=${spec##*:}
  dir=$root/scenes/$scene
  case $scene in
    conference) r="-ab 2 -ad 8192 -as 0 -aa .1 -ar 128 -x 256 -y 256" ;;
    *) r="-ab 2 -ad 2048 -as 0 -aa .1 -ar 128 -x 256 -y 256" ;;
  esac
  ref=$(reference "$scene" "$view" "$r -ps 1")
  (cd "$dir" && oconv "$scene.rad" > "$out/$scene.oct")
  for k in "${!SETTINGS[@]}"; do
    s="${SETTINGS[$k]} -lw 1e-4 -x 256 -y 256"
    o=$out/$scene-s$k
    tb=(); tn=(); tr=()
    for _ in $(seq "$ROUNDS"); do
      if [ -n "$BASE" ]; then
        # shellcheck disable=SC2086
        tb+=("$(cpu "$o.tb" "$BASE" "$dir/$scene.rad" $s -vf "$dir/$view.vf" --threads 1 -o "$o-base.hdr")")
      fi
      # shellcheck disable=SC2086
      tn+=("$(cpu "$o.tn" "$render" "$dir/$scene.rad" $s -vf "$dir/$view.vf" --threads 1 -o "$o.hdr" --stats "$o.json")")
      # shellcheck disable=SC2086
      tr+=("$(cd "$dir" && cpu "$o.tr" sh -c "rpict $s -vf $view.vf $out/$scene.oct > $o-rpict.hdr")")
    done
    err "$o.hdr" "$ref" "$o.txt"
    err "$o-rpict.hdr" "$ref" "$o-rpict.txt"
    mb=-; cb=-
    if [ -n "$BASE" ]; then
      err "$o-base.hdr" "$ref" "$o-base.txt"
      mb=$(figure "$o-base.txt" mean_rel_error); cb=$(median "${tb[@]}")
    fi
    cn=$(median "${tn[@]}"); cr=$(median "${tr[@]}")
    printf '%-11s %-28s %8s %8s %8s %8s %8s %8s %8s %8s %6.2f\n' "$scene" "${SETTINGS[$k]}" \
      "$cb" "$cn" "$cr" "$mb" "$(figure "$o.txt" mean_rel_error)" \
      "$(figure "$o-rpict.txt" mean_rel_error)" "$(figure "$o.txt" rel_rmse)" \
      "$(figure "$o-rpict.txt" rel_rmse)" "$(echo "$cn / $cr" | bc -l)"
  done
done
echo "cpu in user+sys seconds, medians of $ROUNDS interleaved runs; r_new = cpu_new / cpu_rp;"
echo "errors after box reduction to 128x128 against lib.sh's cached references (target/bench-cache)."
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
