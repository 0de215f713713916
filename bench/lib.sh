# Shell functions shared by the rpict comparison benches; source it from a
# bench script after `set -euo pipefail`:
#   . "$(dirname "$0")/lib.sh"
#   bench_setup NAME [release]  # root, peer programs, $render, $work
#                                 (BENCH_PROFILE=dev|release overrides)
#   rpict_image SCENE VIEW OUT "OPTS" [rpict args...]  # prints rpict's rays
#   figure FILE KEY            # one figure of `render compare`'s report
#   json_get FILE a.b          # one value of a --stats file
#   ours SCENE VIEW OUT.hdr OPTS...    # radfarm (+ OUT.json stats); prints seconds
#   theirs SCENE VIEW OUT.hdr OPTS...  # oconv + rpict; prints seconds
#   rtrace_image SCENE VIEW OUT.hdr N OPTS...  # vwrays | rtrace -n N; prints seconds
#   compare_ref TEST REF OUT.txt       # render compare after reduction to 128
#   reference SCENE VIEW "OPTS"        # cached converged reference; prints its path
#   rpict_reference SCENE VIEW "OPTS"  # only its rpict picture (kept across BENCH_FRESH_REF)
#   median X...                        # the median of numbers
# $common holds options given to every radfarm, rpict and rtrace run
# (default -lw 1e-4: rpict's default minimum weight; radfarm's is 1e-3).

# cd to the repository root, put Radiance's programs on PATH, build our
# render (the release profile if $2 is "release", else dev: the images do
# not depend on it), and make target/bench/NAME for the outputs.
bench_setup() {
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  cd "$root"
  eval "$(bash ../shared/tools/radiance-peer target/radiance)"
  if [ "${BENCH_PROFILE:-${2:-dev}}" = release ]; then
    cargo build --release -q
    render=$root/target/release/render
  else
    # Every target of the workspace, as `cargo test --workspace` builds
    # them: the same features, so nothing is rebuilt after the tests (a
    # plain `cargo build` drops the dev-dependencies' features and rebuilds).
    cargo build -q --workspace --all-targets
    render=$root/target/debug/render
  fi
  work=$root/target/bench/$1
  mkdir -p "$work"
}

# rpict_image SCENE VIEW OUT OPTS [ARGS...]: render scenes/SCENE/SCENE.rad
# with rpict from view file VIEW.vf into OUT; prints rpict's total ray count
# (from its -t report).
rpict_image() {
  local scene=$1 view=$2 out=$3 opts=$4
  shift 4
  local dir=$root/scenes/$scene
  (cd "$dir" && oconv "$scene.rad" > "$work/$scene.oct")
  # shellcheck disable=SC2086
  (cd "$dir" && rpict $opts -t 100000 "$@" -vf "$view.vf" "$work/$scene.oct" \
     > "$out" 2> "$out.log")
  awk '/rays,/ { for (i = 1; i < NF; i++) if ($(i + 1) == "rays,") n = $i } END { print n }' \
    "$out.log"
}

# figure FILE KEY: the value of KEY in a `render compare` report.
figure() { awk -v k="$2" '$1 == k { print $2 }' "$1"; }

# json_get FILE PATH: the value at a dotted PATH of a JSON file.
json_get() {
  python3 -c "import json,sys
v=json.load(open(sys.argv[1]))
for k in sys.argv[2].split('.'): v=v[k]
print(v)" "$1" "$2"
}

common=${common:-"-lw 1e-4"}

now() { date +%s.%N; }
# since START: seconds from START (a `now` value) to now.
since() { awk -v s="$1" -v e="$(now)" 'BEGIN { printf "%.3f\n", e - s }'; }
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# ours SCENE VIEW OUT.hdr OPTIONS...: radfarm on scenes/SCENE/SCENE.rad
# from VIEW.vf, statistics in OUT.json; prints the wall time (loading included).
ours() {
  local scene=$1 view=$2 out=$3 s; shift 3
  local dir=$root/scenes/$scene
  s=$(now)
  # shellcheck disable=SC2086
  "$render" "$dir/$scene.rad" $common "$@" -vf "$dir/$view.vf" -o "$out" --stats "${out%.hdr}.json"
  since "$s"
}

# theirs SCENE VIEW OUT.hdr OPTIONS...: oconv + rpict; prints the wall time.
theirs() {
  local scene=$1 view=$2 out=$3 s; shift 3
  local dir=$root/scenes/$scene
  s=$(now)
  # shellcheck disable=SC2086
  (cd "$dir" && oconv "$scene.rad" > "$out.oct" &&
    rpict $common "$@" -vf "$view.vf" "$out.oct" > "$out")
  since "$s"
}

# rtrace_image SCENE VIEW OUT.hdr N OPTIONS...: oconv, then every pixel's
# ray from vwrays through `rtrace -n N` and back into a picture, as
# Radiance users render on N cores; -x/-y in OPTIONS size the view. Prints
# the wall time.
rtrace_image() {
  local scene=$1 view=$2 out=$3 n=$4 s x=512 y=512 a; shift 4
  local dir=$root/scenes/$scene opts=()
  while [ $# -gt 0 ]; do
    case $1 in
      -x) x=$2; shift 2 ;;
      -y) y=$2; shift 2 ;;
      *) opts+=("$1"); shift ;;
    esac
  done
  s=$(now)
  # shellcheck disable=SC2086
  (cd "$dir" && oconv "$scene.rad" > "$out.oct" &&
    a=$(vwrays -d -vf "$view.vf" -x "$x" -y "$y" |
      awk '{ for (i = 1; i < NF; i++) r[$i] = $(i + 1) } END { print "-y", r["-y"], "+x", r["-x"] }') &&
    vwrays -ff -vf "$view.vf" -x "$x" -y "$y" |
    rtrace -n "$n" $common "${opts[@]}" -h- -ff -ov "$out.oct" |
    pvalue -r -df -h $a > "$out")
  since "$s"
}

# compare_ref TEST REF OUT.txt: `render compare` after box reduction to 128.
compare_ref() { "$render" compare "$1" "$2" --reduce 128 > "$3"; }

# mean_errors REF PICTURE...: each picture against REF after box reduction
# to 128; prints "mean_rel rel_rmse pictures mean_rel_sd": the means over
# the pictures, their count, and the sample standard deviation of the mean
# relative errors (0 for one picture).
mean_errors() {
  local ref=$1 p; shift
  for p in "$@"; do
    compare_ref "$p" "$ref" "${p%.hdr}.txt"
    echo "$(figure "${p%.hdr}.txt" mean_rel_error) $(figure "${p%.hdr}.txt" rel_rmse)"
  done | awk '{ m += $1; r += $2; q += $1 * $1; n++ }
    END { sd = n > 1 ? sqrt((q - m * m / n) / (n - 1)) : 0; if (sd != sd) sd = 0
          printf "%.6f %.6f %d %.6f\n", m / n, r / n, n, sd }'
}

# new_second: waits until the clock's second differs from the last call's,
# so that rpict -u+ (seeded by time(0)) draws afresh. time(0) reads the
# kernel's coarse clock, which lags `date` by up to a tick: an rpict
# started within a few ms of the new second still sees the old one (seen
# here: two pictures, 1 s apart by `date`, pixel for pixel the same), so
# the wait ends 0.05 s into the second.
new_second() {
  while [ "$(date +%s)" = "${last_second:-}" ]; do sleep 0.1; done
  sleep 0.05
  last_second=$(date +%s)
}

# distinct_pictures A.hdr B.hdr ...: fails, naming them, if two pictures
# have the same pixels (headers aside): rpict -u+ pictures that share a
# seed are one draw, not independent ones.
distinct_pictures() {
  local p dup
  dup=$(for p in "$@"; do echo "$(sed '1,/^-Y /d' "$p" | md5sum | cut -d' ' -f1) $p"; done |
    sort | awk '$1 == last { print prev, $2 } { last = $1; prev = $2 }')
  if [ -n "$dup" ]; then
    echo "bench: pictures with the same pixels (one draw, not independent): $dup" >&2
    return 1
  fi
}

# reference_dir SCENE VIEW "OPTS": the cache directory of that reference.
reference_dir() {
  local key
  key=$( (cat "$root/scenes/$1"/*.rad "$root/scenes/$1/$2.vf"
    echo "$3 $common v1") | sha256sum | cut -c1-16)
  echo "$root/target/bench-cache/ref-$1-$2-$key"
}

# rpict_reference SCENE VIEW "OPTS": rpict's picture for that reference,
# made once: it depends only on what the key holds (BENCH_FRESH_REF=1
# remakes radfarm's halves, which change with radfarm, not this).
rpict_reference() {
  local dir
  dir=$(reference_dir "$@")
  mkdir -p "$dir"
  if [ ! -f "$dir/rpict.hdr" ] || [ ! -f "$dir/rpict-time.txt" ]; then
    # shellcheck disable=SC2086
    theirs "$1" "$2" "$dir/rpict.tmp.hdr" $3 > "$dir/rpict-time.txt"
    rm -f "$dir/rpict.tmp.hdr.oct"
    mv "$dir/rpict.tmp.hdr" "$dir/rpict.hdr"
  fi
  # A second rpict picture, drawn at random (-u+, seeded by the clock):
  # rpict's default -u- draws every picture from one fixed table, whatever
  # the jitter, so a second -u- picture (at another -pj) would share its
  # random numbers. The two together are rpict's reference made as ours is
  # (two independent pictures, averaged).
  if [ ! -f "$dir/rpict2u.hdr" ]; then
    # shellcheck disable=SC2086
    theirs "$1" "$2" "$dir/rpict2u.tmp.hdr" $3 -u+ > /dev/null
    rm -f "$dir/rpict2u.tmp.hdr.oct"
    mv "$dir/rpict2u.tmp.hdr" "$dir/rpict2u.hdr"
  fi
}

# reference SCENE VIEW "OPTS": a converged reference picture, made once and
# kept in target/bench-cache under a key of the scene's files, the view and
# the options: radfarm as two halves with --seed 1 and 2, each on one
# thread, both at once,
# averaged with pcomb; and rpict at the same options, twice (-pj .67 and
# .66). Beside it: halves.txt (half against half: the reference's own
# noise), rpict.txt (rpict's picture against it), rpicts.txt (rpict's two
# pictures against each other), rpict-mean.txt (the mean of rpict's two
# against it) and times.txt (seconds: half 1, half 2, rpict).
# Prints the reference's path. BENCH_FRESH_REF=1 makes radfarm's halves
# again (rpict's picture is kept: it depends only on the key).
reference() {
  local scene=$1 view=$2 opts=$3 dir t1 t2 tr
  dir=$(reference_dir "$@")
  rpict_reference "$@"
  echo "$scene $view: $opts $common (radfarm --seed 1 and 2, averaged; rpict)" > "$dir/command.txt"
  if [ ! -f "$dir/ref.hdr" ] || [ "${BENCH_FRESH_REF:-0}" = 1 ]; then
    # Each half on one thread, the two at once: halves rendered on several
    # threads share the threads' partition of the frame, which shapes where
    # records are made, so they agreed with each other better than with a
    # sequential render (rpict's or ours): Cornell's 2-thread halves were
    # 0.0117 apart and rpict 0.0129 from their mean; 1-thread halves are
    # 0.0122 apart and rpict 0.0112 from their mean.
    # shellcheck disable=SC2086
    ours "$scene" "$view" "$dir/half1.hdr" $opts --seed 1 --threads 1 > "$dir/t1.txt" &
    local first=$!
    # shellcheck disable=SC2086
    ours "$scene" "$view" "$dir/half2.hdr" $opts --seed 2 --threads 1 > "$dir/t2.txt"
    wait "$first" # its status, so that a failed first half stops the bench
    t1=$(cat "$dir/t1.txt") t2=$(cat "$dir/t2.txt")
    rm -f "$dir/t1.txt" "$dir/t2.txt"
    tr=$(cat "$dir/rpict-time.txt")
    compare_ref "$dir/half1.hdr" "$dir/half2.hdr" "$dir/halves.txt"
    pcomb -s .5 "$dir/half1.hdr" -s .5 "$dir/half2.hdr" > "$dir/ref.tmp.hdr"
    compare_ref "$dir/rpict.hdr" "$dir/ref.tmp.hdr" "$dir/rpict.txt"
    echo "$t1 $t2 $tr" > "$dir/times.txt"
    mv "$dir/ref.tmp.hdr" "$dir/ref.hdr"
  fi
  # rpict's two pictures against each other (its own noise), and their
  # mean (rpict's reference) against ours: reference against reference.
  if [ ! -f "$dir/rpict-mean.txt" ] || [ "$dir/ref.hdr" -nt "$dir/rpict-mean.txt" ] ||
    [ "$dir/rpict2u.hdr" -nt "$dir/rpict-mean.txt" ]; then
    compare_ref "$dir/rpict2u.hdr" "$dir/rpict.hdr" "$dir/rpicts.txt"
    pcomb -s .5 "$dir/rpict.hdr" -s .5 "$dir/rpict2u.hdr" > "$dir/rpict-mean.hdr"
    compare_ref "$dir/rpict-mean.hdr" "$dir/ref.hdr" "$dir/rpict-mean.txt"
  fi
  echo "$dir/ref.hdr"
}
