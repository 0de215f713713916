#!/usr/bin/env bash
# The benchmark of issue 8 in one command: radfarm against Radiance on the
# same scenes, options and machine, in the same run, and the paper's
# Tables 2 to 6 (Villatoro et al., section 7).
#   bench/run.sh quick   # small pictures, every table with its rows (<= 5 min)
#   bench/run.sh full    # the figures for BENCHMARKS.md (<= 60 min; 14.6 min
#                        # with radfarm's halves and rpict's -u+ pictures
#                        # remade, about 20 in all to make every reference)
# Environment:
#   BENCH_SCALE=F     multiplies every picture size (full at 2 makes 256x256
#                     error sweeps and 512x512 farm runs; not timed end to end)
#   BENCH_REPS=N      timed repeats (interleaved; medians are quoted)
#   BENCH_SEEDS="S.." radfarm's seeds in the 1-thread error sweep (the mean
#                     error over them is its figure; quick 0, full 0 3 4 5 6)
#   BENCH_RPICT_RANDOM=N  rpict -u+ pictures per setting (quick 0, full 3)
#   BENCH_PROFILE=dev use the debug build (CI: `cargo test` built it)
#   BENCH_OUT=DIR     where CSVs, plots and BENCHMARKS.md go instead
#   BENCH_FRESH_REF=1 remake the cached references (target/bench-cache)
# quick writes to target/bench/quick/; full to bench/results/ and
# BENCHMARKS.md at the repository root. Each step is in bench/steps/:
# error.sh (references, error against time), threads.sh (threads against
# one), farm.sh (Tables 2
# to 6), animation.sh (the walkthrough); bench/report.py writes the tables
# and checks them (bench/check.sh DIR checks a finished run again).
set -euo pipefail
mode=${1:-}
. "$(dirname "$0")/lib.sh"
scale() { awk -v n="$1" -v f="${BENCH_SCALE:-1}" 'BEGIN { v = int(n * f / 8 + .5) * 8; print (v < 16 ? 16 : v) }'; }
case $mode in
  quick)
    SCENES=(conference:overview)
    SIZE=$(scale 128)
    REF="-ab 2 -ad 256 -as 64 -aa .1 -ar 64"
    declare -A REF_OPTS=()
    REF_SIZE=$SIZE
    SETTINGS=("-ab 1 -ad 64 -as 16 -aa .3" "-ab 2 -ad 128 -as 32 -aa .25")
    REPS=${BENCH_REPS:-1}
    read -r -a SEEDS <<< "${BENCH_SEEDS:-0}"
    RPICT_RANDOM=${BENCH_RPICT_RANDOM:-0}
    FARM_SIZE=$(scale 128)
    FARM_OPTS="-ab 1 -ad 128 -as 32 -aa .2"
    ANIM_SIZE=$(scale 64)
    THREADS_SIZE=$(scale 256)
    THREADS_OPTS="-ab 2 -ad 128 -as 32 -aa .2"
    ;;
  full)
    SCENES=(cornell:front conference:overview)
    # The sweep renders 256x256 and is compared after box reduction to
    # 128x128, as issue 4 asks: a 128x128 picture compared at 128 averages
    # nothing, so one seed's noise decided settings that the reduced
    # comparison (bench/ambient-cpu.sh) shows apart.
    SIZE=$(scale 256)
    # The references: at twice the size, so that box reduction to 128x128
    # averages 4 pixels each; without super-samples (-as 0): they refine
    # the divisions whose first samples stood out, which biases the
    # estimate (Radiance's ambcomp.c says so), so a reference made with
    # them carries the bias of the settings it is meant to judge. The
    # divisions are raised instead. At 128x128
    # -ad 1024 the conference room's halves were 6% apart (issue 4 asks
    # for at most 3%): it gets 8x the divisions.
    REF="-ab 2 -ad 2048 -as 0 -aa .1 -ar 128"
    declare -A REF_OPTS=([conference]="-ab 2 -ad 8192 -as 0 -aa .1 -ar 128")
    REF_SIZE=$(scale 256)
    SETTINGS=("-ab 1 -ad 64 -as 16 -aa .4" "-ab 1 -ad 128 -as 32 -aa .3"
      "-ab 2 -ad 256 -as 64 -aa .2" "-ab 2 -ad 512 -as 128 -aa .15")
    REPS=${BENCH_REPS:-3}
    # radfarm's error moves from seed to seed by 2 to 4% at -ab 2 (one
    # standard deviation) and more at -ab 1, so one picture cannot rank
    # it against rpict: the mean over 5 seeds (not 1 and 2, the
    # references' halves) is its figure, and rpict's expected error is the
    # mean of 3 independent -u+ pictures, beside its default one.
    read -r -a SEEDS <<< "${BENCH_SEEDS:-0 3 4 5 6}"
    RPICT_RANDOM=${BENCH_RPICT_RANDOM:-3}
    FARM_SIZE=$(scale 256)
    FARM_OPTS="-ab 1 -ad 256 -as 64 -aa .15"
    ANIM_SIZE=$(scale 128)
    THREADS_SIZE=$(scale 1024)
    THREADS_OPTS="-ab 2 -ad 256 -as 64 -aa .2"
    ;;
  *)
    echo "usage: bench/run.sh quick|full" >&2
    exit 2
    ;;
esac
# Table 2's window counts and orders: backward is the default; random
# order puts the windows rendered at the same time apart.
T2_WINDOWS=(64:backward 1024:backward 4096:backward 4096:random)
WINDOWS=(4 16 64 256 1024)
SIM_CLIENTS=2,4,8,16,64
ANIM_WINDOWS=25
cores=$(nproc)

started=$(now)
bench_setup "$mode" release
if [ "${BENCH_PROFILE:-release}" = release ]; then
  cargo build --release -q -p radfarm-bench-plot
  plot=$root/target/release/bench-plot
else
  plot=$root/target/debug/bench-plot # built by bench_setup with every target
fi
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
if [ ! -f "$font" ]; then
  (apt-get install -y -q fonts-dejavu-core || { apt-get update -q && apt-get install -y -q fonts-dejavu-core; }) > /dev/null
fi
built=$(since "$started")
if [ "$mode" = full ] && [ -z "${BENCH_OUT:-}" ]; then
  out=$root/bench/results
  md=$root/BENCHMARKS.md
else
  out=${BENCH_OUT:-$work}
  md=$out/BENCHMARKS.md
fi
mkdir -p "$out"
rm -f "$out"/*.csv "$out"/*.png
load_start=$(cut -d' ' -f1-3 /proc/loadavg)

# row FILE.csv FIELD...: appends one CSV row (fields hold no commas).
row() {
  local f=$1; shift
  local IFS=,
  echo "$*" >> "$out/$f"
}
# header FILE.csv "a,b,c": starts a CSV file.
header() { echo "$2" > "$out/$1"; }

for step in error threads farm animation; do
  step_start=$(now)
  echo "bench: $step ..." >&2
  . "$root/bench/steps/$step.sh"
  echo "bench: $step took $(since "$step_start") s" >&2
done

cat > "$out/meta.txt" <<EOF
mode=$mode
scale=${BENCH_SCALE:-1}
reps=$REPS
seeds=${SEEDS[*]}
rpict_random=$RPICT_RANDOM
profile=${BENCH_PROFILE:-release}
command=${BENCH_SCALE:+BENCH_SCALE=$BENCH_SCALE }${BENCH_REPS:+BENCH_REPS=$BENCH_REPS }${BENCH_PROFILE:+BENCH_PROFILE=$BENCH_PROFILE }bench/run.sh $mode
date=$(date -u '+%Y-%m-%d %H:%M UTC')
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src actors bench ':!bench/results' || echo ' (with uncommitted changes)')
cores=$cores
cpu=$(awk -F': ' '/model name/ { print $2; exit }' /proc/cpuinfo)
memory=$(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo)
load_start=$load_start
load_end=$(cut -d' ' -f1-3 /proc/loadavg)
build_s=$built
total_s=$(since "$started")
size=$SIZE
farm_size=$FARM_SIZE
anim_size=$ANIM_SIZE
threads_size=$THREADS_SIZE
threads_opts=$THREADS_OPTS
ref=$(for sc in "${SCENES[@]}"; do sc=${sc%%:*}; printf '%s: %s; ' "$sc" "${REF_OPTS[$sc]:-$REF} -x $REF_SIZE -y $REF_SIZE -ps 1"; done)
farm_opts=$FARM_OPTS
common=$common
EOF
for spec in "${SCENES[@]}"; do
  scene=${spec%%:*}
  for m in single cores; do
    "$plot" --font "$font" --csv "$out/error_time.csv" --x time_s --y mean_rel --series program \
      --where scene="$scene" --where mode=$m --logx --logy --legend ur \
      --title "$scene: mean relative error against time ($([ $m = single ] && echo 1 thread || echo "$cores cores"))" \
      --xlabel "wall time (s)" --ylabel "mean relative error" --out "$out/error-$scene-$m.png"
  done
done
"$plot" --font "$font" --csv "$out/table6.csv" --x windows --y speedup --series clients,source \
  --logx --legend ul --title "window strategy: speedup against windows" --xlabel windows --ylabel speedup \
  --out "$out/table6.png"
python3 "$root/bench/report.py" write "$out" "$md"
python3 "$root/bench/report.py" check "$out" "$md"
echo "bench: $mode done in $(since "$started") s (build $built s); $md" >&2
