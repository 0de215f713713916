#!/usr/bin/env bash
# Daylight skies against rpict (issue 17's "Skies" check).
#
#   bash bench/sky.sh            # results in bench/results/sky.txt
#
# 1. A fisheye (-vta) of the sky alone, for a CIE sky from `gensky +s` and
#    a Perez sky from `gendaylit -W`, each with the usual skyfunc glow sky
#    and ground, at -ab 0 -ps 1: mean relative error of radfarm against
#    rpict (target: under 1%).
# 2. A daylit room (a glazed opening in one wall) under the gendaylit sky
#    at -ab 1 and -ab 2: radfarm against rpict, beside a second rpict
#    (-u+, a fresh random seed) against the first, so radfarm's error can
#    be read against rpict's own noise.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
bench_setup sky
out=$root/bench/results/sky.txt
cd "$work"

sky_tail() {
  cat <<'EOF'

skyfunc glow sky_glow
0
0
4 .9 .9 1.15 0

sky_glow source sky
0
0
4 0 0 1 180

skyfunc glow ground_glow
0
0
4 1.4 .9 .6 0

ground_glow source ground
0
0
4 0 0 -1 180
EOF
}

{ gensky 3 21 12 +s -a 40 -o 105 -m 105; sky_tail; } > cie.rad
{ gendaylit 6 21 10 -a 40 -o 105 -m 105 -W 600 150; sky_tail; } > perez.rad

cat > room.rad <<'EOF'
void plastic wall 0 0 5 .6 .6 .6 0 0
void plastic floormat 0 0 5 .3 .25 .2 0 0
void glass pane 0 0 3 .86 .86 .86
floormat polygon floor 0 0 12 0 0 0 0 5 0 4 5 0 4 0 0
wall polygon ceiling 0 0 12 0 0 3 4 0 3 4 5 3 0 5 3
wall polygon back 0 0 12 0 0 0 4 0 0 4 0 3 0 0 3
wall polygon left 0 0 12 0 0 0 0 0 3 0 5 3 0 5 0
wall polygon right 0 0 12 4 0 0 4 5 0 4 5 3 4 0 3
wall polygon sill 0 0 12 0 5 0 0 5 1 4 5 1 4 5 0
wall polygon head 0 0 12 0 5 2.5 0 5 3 4 5 3 4 5 2.5
wall polygon jambl 0 0 12 0 5 1 0 5 2.5 1 5 2.5 1 5 1
wall polygon jambr 0 0 12 3 5 1 4 5 1 4 5 2.5 3 5 2.5
pane polygon window 0 0 12 1 5 1 1 5 2.5 3 5 2.5 3 5 1
EOF

sky_view="-vta -vp 0 0 0 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180 -x 256 -y 256"
room_view="-vtv -vp 2 .6 1.5 -vd 0 1 -.05 -vu 0 0 1 -vh 70 -vv 50 -x 256 -y 184"
room_opts="-aa .1 -ad 1024 -as 256 -ar 64 -lw 1e-4"

{
  echo "# bench/sky.sh, $(date -u +%FT%TZ), $(nproc) cores"
  echo "# case                  radfarm_vs_rpict(mean_rel rel_rmse)  rpict_u_vs_rpict  radfarm_s  rpict_s"
  for sky in cie perez; do
    oconv $sky.rad > $sky.oct
    s=$(now); rpict $sky_view -ab 0 -ps 1 $sky.oct > $sky-rpict.hdr; tr=$(since "$s")
    s=$(now); "$render" $sky.rad $sky_view -ab 0 -ps 1 -o $sky-radfarm.hdr; tf=$(since "$s")
    "$render" compare $sky-radfarm.hdr $sky-rpict.hdr > $sky.cmp
    printf "%-22s  %s %s  -  %s  %s\n" "fisheye-$sky-ab0" \
      "$(figure $sky.cmp mean_rel_error)" "$(figure $sky.cmp rel_rmse)" "$tf" "$tr"
  done
  for ab in 1 2; do
    cat perez.rad room.rad > lit.rad
    oconv lit.rad > lit.oct
    s=$(now); rpict $room_view -ab $ab $room_opts lit.oct > room$ab-rpict.hdr; tr=$(since "$s")
    new_second
    rpict $room_view -ab $ab $room_opts -u+ lit.oct > room$ab-rpict2.hdr
    s=$(now); "$render" lit.rad $room_view -ab $ab $room_opts -o room$ab-radfarm.hdr; tf=$(since "$s")
    compare_ref room$ab-radfarm.hdr room$ab-rpict.hdr room$ab.cmp
    compare_ref room$ab-rpict2.hdr room$ab-rpict.hdr room$ab-u.cmp
    printf "%-22s  %s %s  %s %s  %s  %s\n" "room-perez-ab$ab" \
      "$(figure room$ab.cmp mean_rel_error)" "$(figure room$ab.cmp rel_rmse)" \
      "$(figure room$ab-u.cmp mean_rel_error)" "$(figure room$ab-u.cmp rel_rmse)" "$tf" "$tr"
  done
  cat > lum.ies <<'EOF'
IESNA:LM-63-1995
[TEST] radfarm luminaire check
TILT=NONE
1 1000 1 5 3 1 2 0.3 0.6 0.0
1.0 1.0 100
0 22.5 45 67.5 90
0 45 90
1000 900 700 400 100
1000 850 650 350 80
1000 800 600 300 60
EOF
  ies2rad -dm -t default -o lum lum.ies
  printf '%s\n' "void plastic floormat 0 0 5 .5 .5 .5 0 0" \
    "floormat polygon floor 0 0 12 -4 -4 0 4 -4 0 4 4 0 -4 4 0" \
    "!xform -t 0 0 3 lum.rad" > lumroom.rad
  oconv lumroom.rad > lumroom.oct
  ill="-vtl -vp 0 0 2.9 -vd 0 0 -1 -vu 0 1 0 -vh 8 -vv 8 -x 256 -y 256 -i -ab 0"
  s=$(now); rpict $ill lumroom.oct > lum-rpict.hdr; tr=$(since "$s")
  new_second
  rpict $ill -u+ lumroom.oct > lum-rpict2.hdr
  s=$(now); "$render" lumroom.rad $ill -o lum-radfarm.hdr; tf=$(since "$s")
  "$render" compare lum-radfarm.hdr lum-rpict.hdr > lum.cmp
  "$render" compare lum-rpict2.hdr lum-rpict.hdr > lum-u.cmp
  printf "%-22s  %s %s  %s %s  %s  %s   (mean illuminance bias: radfarm %s, rpict -u+ %s)\n" "ies2rad-floor-i" \
    "$(figure lum.cmp mean_rel_error)" "$(figure lum.cmp rel_rmse)" \
    "$(figure lum-u.cmp mean_rel_error)" "$(figure lum-u.cmp rel_rmse)" "$tf" "$tr" \
    "$(figure lum.cmp bias)" "$(figure lum-u.cmp bias)"
} | tee "$out"
