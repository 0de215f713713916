#!/usr/bin/env bash
# Primary rays of window pieces against the sequential render (issue 5,
# DESIGN.md section 3 fact 2):
#   bench/windows.sh [scene.rad view.vf] [-x 512 -y 512 -ps 4 -pt .05]
# Defaults: the conference room's overview at 512x512 (fitted to the view),
# -ab 0 -ps 4 -pt .05 -pj 0, for 1, 4, 16, 64, 256 and 1024 windows. The
# counts do not depend on the build profile, so the dev profile is used.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cargo run -q --example windows -- "$@"
