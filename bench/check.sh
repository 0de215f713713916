#!/usr/bin/env bash
# Checks a finished bench/run.sh: every table has its rows and no figure is
# missing or not a number (bench/report.py check). run.sh runs it itself.
#   bench/check.sh quick          # target/bench/quick
#   bench/check.sh full           # bench/results and BENCHMARKS.md
#   bench/check.sh DIR FILE.md
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
case ${1:-quick} in
  quick) set -- "$root/target/bench/quick" "$root/target/bench/quick/BENCHMARKS.md" ;;
  full) set -- "$root/bench/results" "$root/BENCHMARKS.md" ;;
esac
exec python3 "$root/bench/report.py" check "$1" "$2"
