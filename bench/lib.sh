# Shell functions shared by the rpict comparison benches; source it from a
# bench script after `set -euo pipefail`:
#   . "$(dirname "$0")/lib.sh"
#   bench_setup NAME [release]  # root, peer programs, $render, $work
#                                 (BENCH_PROFILE=dev|release overrides)
#   rpict_image SCENE VIEW OUT "OPTS" [rpict args...]  # prints rpict's rays
#   figure FILE KEY            # one figure of `render compare`'s report
#   json_get FILE a.b          # one value of a --stats file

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
    cargo build -q --bin render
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
