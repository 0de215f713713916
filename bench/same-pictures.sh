#!/usr/bin/env bash
# bench/same-pictures.sh [BASE]: does a change leave every picture as it
# was? Builds `render` at commit BASE (default: the parent of HEAD) in a
# worktree of its own and the working tree's `render`, renders the same
# set of pictures with both, and compares them byte for byte:
#
#   sequential -ab 0 (2 threads) and -ab 2 (1 thread), Cornell, conference
#   and the hard scene; --strategy window with 2 clients, scanbar, static
#   (2 clients each), animation (two frames), window at -ab 1 on one
#   single-threaded client; and a loopback --listen render with one
#   `render worker`.
#
# The farm renders are at -ab 0 (or on one thread) because only there is
# the picture a function of the settings alone: with several threads or
# clients sharing an ambient cache, which value is computed first depends
# on timing. Exit status 0 when every pair is identical; a table of the
# pairs either way. Outputs stay in target/same-pictures/{base,head}/.
# PROFILE=release builds both with the release profile (default dev: the
# pictures do not depend on it, and the tests' build is reused).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
base=$(git rev-parse --verify "${1:-HEAD~1}^{commit}")
profile=${PROFILE:-dev}
work=$root/target/same-pictures
mkdir -p "$work"
flag=() dir=debug
if [ "$profile" = release ]; then flag=(--release) dir=release; fi

# --- the two binaries ---
src=$work/base-src
if [ ! -d "$src" ]; then
  git worktree add --detach "$src" "$base" > /dev/null
else
  git -C "$src" checkout -q --detach "$base"
fi
if [ ! -d "$work/base-target/$dir" ] && [ -d "target/$dir/deps" ]; then
  # Registry crates compile the same in both trees: start from ours.
  mkdir -p "$work/base-target"
  cp -r "target/$dir" "$work/base-target/"
fi
echo "building render at base $(git rev-parse --short "$base") ($profile)" >&2
(cd "$src" && CARGO_TARGET_DIR=$work/base-target cargo build -q "${flag[@]}" --bin render)
echo "building render in the working tree ($profile)" >&2
cargo build -q "${flag[@]}" --bin render
declare -A bin=([base]=$work/base-target/$dir/render [head]=$root/target/$dir/render)

# --- the pictures ---
cornell=(scenes/cornell/cornell.rad -vf scenes/cornell/front.vf)
conference=(scenes/conference/conference.rad -vf scenes/conference/overview.vf)
hard=(scenes/hard/hard.rad -vf scenes/hard/grazing.vf)
small=(-x 96 -y 96 --no-progress)
views=$work/two.views
printf '%s\n' "-vp 2.75 -7.2 2.75" "-vp 2.5 -7.0 2.6 -vd 0.05 1 0" > "$views"

# render_set WHO: every picture with ${bin[WHO]} into $work/WHO/.
render_set() {
  local who=$1 r=${bin[$1]} out=$work/$1
  rm -rf "$out"
  mkdir -p "$out"
  "$r" "${cornell[@]}" "${small[@]}" -ab 0 --threads 2 -o "$out/seq-ab0-cornell.hdr"
  "$r" "${conference[@]}" "${small[@]}" -ab 0 --threads 2 -o "$out/seq-ab0-conference.hdr"
  "$r" "${hard[@]}" "${small[@]}" -ab 0 --threads 2 -o "$out/seq-ab0-hard.hdr"
  "$r" "${cornell[@]}" "${small[@]}" -ab 2 -ad 64 -as 16 --threads 1 -o "$out/seq-ab2-cornell.hdr"
  "$r" "${conference[@]}" "${small[@]}" -ab 2 -ad 64 -as 16 --threads 1 \
    -o "$out/seq-ab2-conference.hdr"
  "$r" "${cornell[@]}" "${small[@]}" -ab 0 --strategy window --windows 16 --clients 2 \
    -o "$out/window-2clients.hdr"
  "$r" "${cornell[@]}" "${small[@]}" -ab 1 -ad 32 --strategy window --windows 16 \
    --clients 1 --client-threads 1 -o "$out/window-ab1-1thread.hdr"
  "$r" "${cornell[@]}" "${small[@]}" -ab 0 --strategy scanbar --clients 2 -o "$out/scanbar.hdr"
  "$r" "${cornell[@]}" "${small[@]}" -ab 0 --strategy static --clients 2 -o "$out/static.hdr"
  "$r" "${cornell[@]}" "${small[@]}" -ab 0 --strategy animation --windows 16 --clients 2 \
    --views "$views" -o "$out/animation%d.hdr"
  listen_render "$r" "$out/listen-1worker.hdr"
}

# listen_render RENDER OUT: a --listen server on loopback with no local
# client and one `render worker`.
listen_render() {
  local r=$1 out=$2 log=$2.server.log addr=
  RADFARM_TOKEN=same-pictures "$r" "${cornell[@]}" "${small[@]}" -ab 0 \
    --strategy window --windows 16 --listen 127.0.0.1:0 --clients 0 --wait-workers 1 \
    -o "$out" 2> "$log" &
  local server=$!
  for _ in $(seq 1 200); do
    addr=$(sed -n 's/.*listening on \([0-9.]*:[0-9]*\).*/\1/p' "$log" | head -n 1)
    [ -n "$addr" ] && break
    sleep 0.05
  done
  if [ -z "$addr" ]; then
    kill "$server" 2> /dev/null || true
    echo "the server printed no 'listening on' line:" >&2
    cat "$log" >&2
    return 1
  fi
  # The worker's own exit status is not the test: once the job is done
  # it may lose the server before hearing so (it then says it retried).
  RADFARM_TOKEN=same-pictures "$r" worker --connect "$addr" --threads 2 \
    --cache "$work/cache" 2> "$out.worker.log" || echo "$1: worker exited with $?" >&2
  wait "$server"
}

for who in base head; do
  echo "rendering with $who" >&2
  render_set "$who"
done

# --- the comparison ---
differ=0 n=0
printf '%-28s %s\n' picture result
for f in "$work"/base/*.hdr; do
  name=$(basename "$f")
  n=$((n + 1))
  if cmp -s "$f" "$work/head/$name"; then
    printf '%-28s %s\n' "$name" identical
  else
    printf '%-28s %s\n' "$name" DIFFERENT
    differ=$((differ + 1))
  fi
done
echo "$((n - differ)) of $n pictures byte-identical (base $(git rev-parse --short "$base"), head $(git rev-parse --short HEAD)$(git diff --quiet || echo ' + working tree'))"
[ "$differ" -eq 0 ]
