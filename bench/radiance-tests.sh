#!/usr/bin/env bash
# Radiance's own render test suite (../shared/radiance-tests, from
# Radiance's test/renders) as a radfarm benchmark:
#   bench/radiance-tests.sh [OPTIONS] [NAME ...]   # NAME.rif, default all
# Options:
#   --views LIST     only these views, comma-separated NAME_VIEW (inst_def,mist_def)
#   --skip-rpict     never run rpict: reuse bench/results/radiance-tests-rpict/
#                    (a view missing there shows "-")
#   --fresh-rpict    render rpict again even where the cache holds the view
#   --timeout SECS   budget of each render (default 3600); over it: `timeout`
#   --jobs N         views at once (default 1: timings on an unloaded machine)
#   --res N          rad's RESOLUTION (default the rif's, 1024): a quicker,
#                    noisier run; the cache keys include it
#   --out DIR        where the table and the rpict cache go (bench/results)
#   --render PATH    radfarm's render (default target/release/render, built
#                    once with `cargo build --release` if absent; also
#                    $RADFARM_RENDER)
# For each view: rad -n -e -v VIEW NAME.rif (in a scratch copy of the
# suite, target/bench/radiance-tests/NAME_VIEW) gives rad's exact commands.
# Its oconv/mkillum/mkpmap steps run as rad prints them; radfarm gets the
# oconv inputs (and mkillum's output) and the same rpict options
# (`@file`s expanded; -af its own file; -u, -ms, -t left out, see
# bench/radiance_tests.py), on one thread, the ambient overture first as
# rad does, then rad's pfilt step. radfarm's unsupported types (from
# --skip-unsupported's warnings on a 1x1 render) and rpict options it
# lacks make a view `blocked by ...`. Both pictures are reduced as the
# references were (pfilt -1 -r 1 -x 128 -y 128 -pa 1) and compared with
# ref/NAME_VIEW.hdr by radcompare's test (-rel 0.007 -rms 0.1 -max 1.5,
# computed in bench/radiance_tests.py: the peer has no radcompare).
# A view that needs an absent file (sunset.hdr, vase.rtm, blinds20c.xml)
# gets a stand-in (flower.hdr, cab.obj through obj2mesh, sawtooth.xml) and
# radfarm is compared with a fresh rpict render instead of ref/.
# Times are wall seconds of the renders alone (both overture and picture;
# not oconv, mkillum or loading differences), under nice -n 10.
# Output: bench/results/radiance-tests.tsv (rows of earlier runs kept for
# views not rerun) and a markdown table with a summary, on stdout and in
# bench/results/radiance-tests.md.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
. "$here/lib.sh"
suite=${RADIANCE_TESTS:-$root/../shared/radiance-tests}
results=$root/bench/results
cache=$results/radiance-tests-rpict
work=$root/target/bench/radiance-tests
py="python3 -B $here/radiance_tests.py"
absent=(sunset.hdr vase.rtm blinds20c.xml)

views="" skip_rpict=0 fresh_rpict=0 budget=3600 jobs=1 res="" render=${RADFARM_RENDER:-}
rifs=()
while [ $# -gt 0 ]; do
  case $1 in
    --views) views=$2; shift 2 ;;
    --skip-rpict) skip_rpict=1; shift ;;
    --fresh-rpict) fresh_rpict=1; shift ;;
    --timeout) budget=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --res) res=$2; shift 2 ;;
    --render) render=$2; shift 2 ;;
    --out) results=$(mkdir -p "$2" && cd "$2" && pwd); cache=$results/radiance-tests-rpict; shift 2 ;;
    -h|--help) sed -n '2,/^set -e/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) echo "radiance-tests: unknown option $1" >&2; exit 2 ;;
    *) rifs+=("${1%.rif}"); shift ;;
  esac
done
eval "$(bash "$root/../shared/tools/radiance-peer" "$root/target/radiance")"
if [ -z "$render" ]; then
  render=$root/target/release/render
  [ -x "$render" ] || (cd "$root" && cargo build --release -q)
fi
render=$(cd "$(dirname "$render")" && pwd)/$(basename "$render")
[ ${#rifs[@]} -gt 0 ] || mapfile -t rifs < <(cd "$suite" && ls ./*.rif | sed 's|^\./||; s|\.rif$||')
mkdir -p "$work/rows" "$cache"
"$render" --help > "$work/help.txt"
commit=$(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet -- src || echo +)

# timed SECONDS_FILE CMD...: runs CMD under nice and the budget, writes its
# wall seconds to SECONDS_FILE; returns 124 on timeout, else CMD's status.
timed() {
  local out=$1 s rc=0; shift
  s=$(now)
  timeout -k 10 "$budget" nice -n 10 "$@" || rc=$?
  since "$s" > "$out"
  return $rc
}

# field NAME: the tab-separated values of plan line NAME (one a line).
field() { awk -F'\t' -v k="$1" '$1 == k { for (i = 2; i <= NF; i++) print $i }' plan.tsv; }

# reduce IN OUT: the suite's reduction to 128x128.
reduce() { pfilt -1 -r 1 -x 128 -y 128 -pa 1 "$1" > "$2"; }

# cmp REF PIC: radcompare's figures of PIC against REF ("mean rms max").
# A --res run's rounding can leave PIC a row off REF (128x125 against
# 128x124): PIC is then resampled to REF's size first (pfilt -pa 0).
cmp() {
  local size
  size=$(getinfo -d < "$1" | tr -s ' ')
  if [ "$size" != "$(getinfo -d < "$2" | tr -s ' ')" ]; then
    # shellcheck disable=SC2086
    pfilt -1 -r 1 -pa 0 $(echo "$size" | awk '{ print "-x", $4, "-y", $2 }') "$2" > "fit-${2##*/}"
    set -- "$1" "fit-${2##*/}"
  fi
  $py compare "$1" "$2"
}

# stand_ins: the absent files' stand-ins in the scratch directory.
stand_ins() {
  [ -e sunset.hdr ] || [ ! -e flower.hdr ] || cp "$suite/flower.hdr" sunset.hdr
  [ -e blinds20c.xml ] || [ ! -e sawtooth.xml ] || cp "$suite/sawtooth.xml" blinds20c.xml
  [ -e vase.rtm ] || [ ! -e cab.obj ] || obj2mesh "$suite/cab.obj" vase.rtm 2> /dev/null
}

# rpict_view ENTRY KEY: rpict's steps as rad prints them, then rad's pfilt and
# the reduction, into the cache (rpict.hdr at 128, seconds, key); reused
# while the key (rad's commands, the stand-ins) is the same.
rpict_view() {
  local c=$cache/$1 key=$2 t rc=0 total=0
  if [ "$fresh_rpict" = 0 ] && [ -f "$c/key.txt" ] && [ "$(cat "$c/key.txt")" = "$key" ] &&
    { [ -f "$c/rpict.hdr" ] || [ "$(cat "$c/budget.txt" 2> /dev/null || echo 0)" -ge "$budget" ]; }; then
    return 0
  fi
  [ "$skip_rpict" = 1 ] && return 0
  rm -rf "$c" && mkdir -p "$c"
  while IFS= read -r cmd; do
    timeout -k 10 "$budget" nice -n 10 sh -c "$cmd" 2>> prep.err || rc=$?
  done < <(field rpict_prep)
  while IFS= read -r cmd; do
    [ $rc = 0 ] || break
    timed t.txt sh -c "$cmd" 2>> rpict.err || rc=$?
    t=$(cat t.txt); total=$(awk -v a="$total" -v b="$t" 'BEGIN { print a + b }')
    [ $rc = 0 ] || break
  done < <(field rpict)
  echo "$key" > "$c/key.txt"
  echo "$budget" > "$c/budget.txt"
  if [ $rc = 124 ]; then echo timeout > "$c/seconds.txt"; return 0; fi
  [ $rc = 0 ] || { echo "error" > "$c/seconds.txt"; return 0; }
  printf '%.1f\n' "$total" > "$c/seconds.txt"
  if [ -n "$(field unf)" ]; then
    # shellcheck disable=SC2046
    pfilt $(field pfilt) "$(field unf)" > "$(field hdr)"
  fi
  reduce "$(field hdr)" "$c/rpict.hdr"
}

# ours_view: radfarm's overture and picture, rad's pfilt, the reduction
# to ours.hdr; prints "ok SECONDS", "timeout" or "error".
ours_view() {
  local rc=0 t total=0 inputs
  mapfile -t inputs < <(field inputs)
  rm -f ours.amb
  if [ -n "$(field ours_pre)" ]; then
    mapfile -t a < <(field ours_pre)
    timed t.txt "$render" "${inputs[@]}" "${a[@]}" --threads 1 --no-progress -o - \
      > /dev/null 2>> ours.err || rc=$?
    total=$(cat t.txt)
  fi
  if [ $rc = 0 ]; then
    mapfile -t a < <(field ours)
    timed t.txt "$render" "${inputs[@]}" "${a[@]}" --threads 1 --no-progress -o ours_full.hdr \
      2>> ours.err || rc=$?
    total=$(awk -v a="$total" -v b="$(cat t.txt)" 'BEGIN { print a + b }')
  fi
  if [ $rc = 124 ]; then echo timeout; return; fi
  [ $rc = 0 ] || { echo error; return; }
  if [ -n "$(field unf)" ]; then
    # shellcheck disable=SC2046
    pfilt $(field pfilt) ours_full.hdr > ours_rad.hdr
  else
    mv ours_full.hdr ours_rad.hdr
  fi
  reduce ours_rad.hdr ours.hdr
  printf 'ok %.1f\n' "$total"
}

# run_view NAME VIEW: one row of results in $work/rows/NAME_VIEW.tsv.
run_view() {
  local name=$1 view=$2 d=$work/$1_$2 f
  local status="" against=ref om=- or=- ox=- rm_=- rr=- rx=- os=- rs=- blocked=- missing dropped
  rm -rf "$d" && mkdir -p "$d" && cd "$d"
  for f in "$suite"/*; do [ "${f##*/}" = ref ] || ln -s "$f" .; done
  stand_ins
  rad -n -e -v "$view" "$name.rif" ${res:+RES=$res} > rad.txt 2> rad.err
  $py plan rad.txt . "$work/help.txt" plan.tsv
  missing=$($py needs plan.tsv . "${absent[@]}")
  dropped=$(field dropped | paste -sd, -)
  while IFS= read -r cmd; do
    timeout -k 10 "$budget" nice -n 10 sh -c "$cmd" 2>> prep.err ||
      status="error: rad's step failed: ${cmd%% *}"
  done < <(field prep)
  [ -f "$suite/ref/${name}_$view.hdr" ] || against="rpict (no ref)"
  [ -z "$missing" ] || against="rpict (stand-in)"

  # What radfarm lacks: unsupported types, then rpict options.
  mapfile -t inputs < <(field inputs)
  if [ -z "$status" ] && ! "$render" "${inputs[@]}" --skip-unsupported -x 1 -y 1 \
    --threads 1 --no-progress -o census.hdr 2> census.err; then
    status="error: $(grep -m1 . census.err | cut -c1-120 | tr '\t|' '  ')"
  fi
  blocked=$( { $py census census.err | tr , '\n'; field blocked; } | grep . | paste -sd, - || true)
  [ -z "$status" ] && [ -n "$blocked" ] && status="blocked by $blocked"

  local key
  # The key holds what rpict's picture depends on, not radfarm's side.
  key=$( (grep -E '^(prep|rpict_prep|rpict|pfilt|unf|hdr)'$'\t' plan.tsv
    echo "stand-ins: $missing"; sha256sum < "$(command -v rpict)") | sha256sum | cut -c1-16)
  # One cache entry per view and resolution: NAME_VIEW, or NAME_VIEW-resN.
  local entry=${name}_$view${res:+-res$res}
  case $status in "" | blocked*) rpict_view "$entry" "$key" ;; esac
  local c=$cache/$entry
  if [ -f "$c/seconds.txt" ] && [ "$(cat "$c/key.txt")" = "$key" ]; then rs=$(cat "$c/seconds.txt"); fi
  if [ -f "$c/rpict.hdr" ] && [ "$against" = ref ] && [ "$rs" != - ]; then
    read -r rm_ rr rx < <(cmp "$suite/ref/${name}_$view.hdr" "$c/rpict.hdr")
  fi

  if [ -z "$status" ]; then
    local r
    r=$(ours_view)
    case $r in
      ok*) os=${r#ok }
        if [ "$against" = ref ]; then
          read -r om or ox < <(cmp "$suite/ref/${name}_$view.hdr" ours.hdr)
        elif [ -f "$c/rpict.hdr" ] && [ "$rs" != - ]; then
          read -r om or ox < <(cmp "$c/rpict.hdr" ours.hdr)
        fi
        if [ "$om" = - ]; then status="rendered (no rpict picture to compare)"
        else status=$($py verdict "$or" "$ox"); fi ;;
      timeout) status=timeout ;;
      *) status="error: $(grep -m1 . ours.err | cut -c1-120 | tr '\t|' '  ')" ;;
    esac
  fi
  row_head > "$work/rows/${name}_$view.tsv"
  printf '%s\t' "$name" "$view" "$status" "$against" "$om" "$or" "$ox" "$rm_" "$rr" "$rx" "$os" "$rs" \
    "${blocked:--}" "${missing:--}" "${dropped:--}" >> "$work/rows/${name}_$view.tsv"
  printf '%s\t%s\n' "$commit" "${res:-rif}" >> "$work/rows/${name}_$view.tsv"
}

row_head() {
  printf '%s\n' "rif view status against ours_mean ours_rms ours_max rpict_mean rpict_rms rpict_max ours_s rpict_s blocked missing dropped commit res" |
    tr ' ' '\t'
}

s=$(now)
rows=()
for name in "${rifs[@]}"; do
  for view in $(sed -n 's/^view *= *\([a-zA-Z][a-zA-Z0-9]*\) .*$/\1/p' "$suite/$name.rif"); do
    if [ -n "$views" ] && [[ ",$views," != *",${name}_$view,"* ]]; then continue; fi
    rows+=("$work/rows/${name}_$view.tsv")
    rm -f "${rows[-1]}"
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
    echo "radiance-tests: ${name}_$view" >&2
    # run_view in a subshell of its own keeps set -e; a view the script
    # itself fails on still gets a row.
    {
      (run_view "$name" "$view") > "$work/${name}_$view.log" 2>&1 &
      wait $! || true
      if [ ! -f "${rows[-1]}" ]; then
        row_head > "${rows[-1]}"
        printf '%s\t%s\terror: the script failed (%s)%s\t%s\n' "$name" "$view" \
          "$work/${name}_$view.log" "$(printf '\t-%.0s' {1..12})" "$commit	${res:-rif}" >> "${rows[-1]}"
      fi
    } &
  done
done
wait || true
for r in "${rows[@]}"; do
  [ -f "$r" ] || { echo "radiance-tests: no result for ${r##*/} (see its .log in $work)" >&2; exit 1; }
done
[ ${#rows[@]} -gt 0 ] || { echo "radiance-tests: no view selected" >&2; exit 2; }
$py merge "$results/radiance-tests.tsv" "${rows[@]}"
{
  echo "Radiance's render test suite: radfarm $commit (${render#"$root"/}), rad RESOLUTION" \
    "${res:-of the rifs}, $(date -u '+%Y-%m-%d %H:%M') UTC; this run: ${#rows[@]} views in" \
    "$(since "$s") s, --jobs $jobs, --timeout $budget. Errors are radcompare's (relative" \
    "differences, floor 0.007; pass: rms <= 0.1 and max <= 1.5). rpict's seconds are those" \
    "of the run that made its cached picture; radfarm/rpict is their ratio (below 1: radfarm faster);" \
    "res: rad's RESOLUTION of the row (rif: the rif's own, 1024)."
  echo
  $py table "$results/radiance-tests.tsv"
} | tee "$results/radiance-tests.md"
