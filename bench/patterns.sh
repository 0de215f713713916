#!/usr/bin/env bash
# Patterns and textures against rpict: the cost of one evaluation, and a
# pattern-heavy scene on one thread (issue 17's "Speed" check).
#
#   bash bench/patterns.sh [REPEATS]      # results in bench/results/patterns.txt
#
# Cost per evaluation is measured by difference: the same picture with and
# without the modifier, (t_with - t_without) / evaluations, where every
# pixel's one ray evaluates it once (-ps 1, -ab 0, no source in view).
#   skybright: a 1024x1024 fisheye of a gensky sky (`skybr` of
#              skybright.cal on the sky glow) against a plain glow;
#   texfunc:   a 1024x1024 view of a floor with a noise3 bump texture
#              against the bare floor (the perturbed normal changes only
#              the reflection, so the ray count is the same).
# The scene time is a room whose floor, walls and ball carry a noise3
# colorfunc, a texfunc, a colorpict and a mixfunc, under the gensky sky,
# -ab 1, one thread each (radfarm --threads 1, rpict). Medians of REPEATS
# runs (default 3); the error column is radfarm against rpict (mean
# relative, after reduction to 128) beside rpict -u+ against rpict.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
bench_setup patterns release
reps=${1:-3}
out=$root/bench/results/patterns.txt
cd "$work"

# The sky without the sun (a sun in view would be drawn, not evaluated).
gensky 3 21 12 +s -a 40 -o 105 -m 105 > sun.rad
awk 'BEGIN{skip=0} /^void brightfunc skyfunc/{p=1} p' sun.rad > skyfunc.rad
cat > glows.rad <<'EOF'

skyfunc glow sky_glow
0
0
4 .9 .9 1.15 0

sky_glow source sky
0
0
4 0 0 1 180
EOF
cat skyfunc.rad glows.rad > sky-with.rad
sed 's/^skyfunc glow sky_glow/void glow sky_glow/' glows.rad > sky-without.rad

cat > bumps.cal <<'EOF'
bx = .05*noise3x(Px*4, Py*4, Pz*4);
by = .05*noise3y(Px*4, Py*4, Pz*4);
bz = .05*noise3z(Px*4, Py*4, Pz*4);
EOF
cat > floor-base.rad <<'EOF'
void glow white 0 0 4 1 1 1 0
white source sky 0 0 4 0 0 1 180
EOF
floor() { # $1: the floor's modifier chain head
  cat floor-base.rad
  echo "$1"
  echo "tex metal floormat 0 0 5 .6 .6 .6 .95 0"
  echo "floormat polygon floor 0 0 12 -50 -50 0 50 -50 0 50 50 0 -50 50 0"
}
floor "void texfunc tex 4 bx by bz bumps.cal
0
0" > tex-with.rad
floor "void brightfunc tex 2 1 .
0
0" > tex-without.rad

cat > room.cal <<'EOF'
wood_r = .5 + .2*noise3(Px*3, Py*.3, Pz*3);
wood_g = .8*wood_r; wood_b = .5*wood_r;
wx = .03*noise3x(Px*8, Py*8, Pz*8); wy = .03*noise3y(Px*8, Py*8, Pz*8); wz = 0;
u = frac(Px/2); v = frac(Pz/2);
stripe = if(sin(Py*6), 1, 0);
EOF
picture=$root/../shared/radiance-tests/flower.hdr
cp "$picture" flower.hdr
cat sun.rad glows.rad > heavy.rad
cat >> heavy.rad <<'EOF'
void colorfunc wood 4 wood_r wood_g wood_b room.cal
0
0
wood texfunc grain 4 wx wy wz room.cal
0
0
grain plastic floormat 0 0 5 .8 .8 .8 .02 .05
void colorpict poster 7 red green blue flower.hdr room.cal u v
0
0
poster plastic wallmat 0 0 5 .7 .7 .7 0 0
void plastic red 0 0 5 .6 .1 .1 0 0
void plastic blue 0 0 5 .1 .1 .6 0 0
void mixfunc stripes 4 red blue stripe room.cal
0
0
floormat polygon floor 0 0 12 0 0 0 6 0 0 6 6 0 0 6 0
wallmat polygon back 0 0 12 0 6 0 6 6 0 6 6 3 0 6 3
wallmat polygon left 0 0 12 0 0 0 0 0 3 0 6 3 0 6 0
stripes sphere ball 0 0 4 3 3.5 .8 .8
EOF
cat >> room.cal <<'EOF'
red(r, g, b) = r; green(r, g, b) = g; blue(r, g, b) = b;
EOF

sky_view="-vta -vp 0 0 0 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180 -x 1024 -y 1024 -ab 0 -ps 1"
tex_view="-vtv -vp 0 0 2 -vd 0 0 -1 -vu 0 1 0 -vh 90 -vv 90 -x 1024 -y 1024 -ab 0 -ps 1"
heavy_view="-vtv -vp 5.5 .5 1.6 -vd -1 1 -.2 -vu 0 0 1 -vh 70 -vv 55 -x 384 -y 300"
heavy_opts="-ab 1 -aa .15 -ad 512 -as 128 -ar 32 -lw 1e-4"

# time_ours FILE OPTS...: median seconds of radfarm --threads 1 on FILE.
time_ours() {
  local f=$1 t=(); shift
  for _ in $(seq "$reps"); do
    s=$(now); "$render" "$f" "$@" --threads 1 -o "${f%.rad}-radfarm.hdr" 2>/dev/null; t+=("$(since "$s")")
  done
  median "${t[@]}"
}
time_rpict() {
  local f=$1 t=(); shift
  oconv "$f" > "${f%.rad}.oct"
  for _ in $(seq "$reps"); do
    s=$(now); rpict "$@" "${f%.rad}.oct" > "${f%.rad}-rpict.hdr"; t+=("$(since "$s")")
  done
  median "${t[@]}"
}

{
  echo "# bench/patterns.sh, $(date -u +%FT%TZ), $(nproc) cores, medians of $reps"
  echo "# evaluation cost: (with - without) / evaluations, ns"
  for case in sky tex; do
    view_var=${case}_view
    # shellcheck disable=SC2086
    n=$(python3 -c "print(1024*1024)")
    # shellcheck disable=SC2086
    ow=$(time_ours $case-with.rad ${!view_var}); oo=$(time_ours $case-without.rad ${!view_var})
    # shellcheck disable=SC2086
    rw=$(time_rpict $case-with.rad ${!view_var}); ro=$(time_rpict $case-without.rad ${!view_var})
    awk -v c="$case" -v ow="$ow" -v oo="$oo" -v rw="$rw" -v ro="$ro" -v n="$n" 'BEGIN {
      a = (ow - oo) / n * 1e9; b = (rw - ro) / n * 1e9
      printf "%-10s radfarm %.0f ns (%.3f s - %.3f s)  rpict %.0f ns (%.3f s - %.3f s)  ratio %.2f\n",
        c, a, ow, oo, b, rw, ro, (b > 0 ? a / b : 0) }'
  done
  echo "# pattern-heavy room, -ab 1, one thread"
  # shellcheck disable=SC2086
  tf=$(time_ours heavy.rad $heavy_view $heavy_opts)
  # shellcheck disable=SC2086
  tr=$(time_rpict heavy.rad $heavy_view $heavy_opts)
  new_second
  # shellcheck disable=SC2086
  rpict $heavy_view $heavy_opts -u+ heavy.oct > heavy-rpict2.hdr
  compare_ref heavy-radfarm.hdr heavy-rpict.hdr heavy.cmp
  compare_ref heavy-rpict2.hdr heavy-rpict.hdr heavy-u.cmp
  awk -v tf="$tf" -v tr="$tr" -v ef="$(figure heavy.cmp mean_rel_error)" -v eu="$(figure heavy-u.cmp mean_rel_error)" 'BEGIN {
    printf "heavy      radfarm %.2f s  rpict %.2f s  ratio %.2f  error radfarm-vs-rpict %s  rpict-u-vs-rpict %s\n",
      tf, tr, tf / tr, ef, eu }'
} | tee "$out"
