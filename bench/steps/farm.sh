# Sourced by bench/run.sh: the actor system on the conference room at
# $FARM_OPTS, $FARM_SIZE x $FARM_SIZE, against the paper's Tables 2 to 6.
# Measured here: Table 2 (4 local clients, windows, ambient sharing off and
# on) and every strategy with 2 local clients of one thread against one
# sequential thread (this machine has $cores cores). Simulated (`render
# simulate` on the sequential render's cost map, windows charged what a
# one-client window render measured): 2 to 64 clients.
# Writes table2.csv to table6.csv and simulate.txt.
scene=conference; view=overview
fw=$work/farm
mkdir -p "$fw"
sz=(-x "$FARM_SIZE" -y "$FARM_SIZE")

# Table 2: rays and time, 4 clients, windows (N:ORDER), sharing off and on.
header table2.csv "windows,order,share,rays,time_s"
for spec in "${T2_WINDOWS[@]}"; do
  n=${spec%%:*} order=${spec#*:}
  for share in off on; do
    # shellcheck disable=SC2086
    t=$(ours $scene $view "$fw/t2-$n-$order-$share.hdr" $FARM_OPTS "${sz[@]}" --strategy window \
      --windows "$n" --order "$order" --clients 4 --client-threads 1 --ambient-share $share)
    row table2.csv "$n" "$order" "$share" "$(json_get "$fw/t2-$n-$order-$share.json" rays.total)" "$t"
  done
done

# The cost map of the sequential render, one of a window render per window
# count (one client of one thread: what each window really costs, pattern
# restart included), and the simulator on them: rows `window-Nb*` charge
# the windows' measured rays.
# shellcheck disable=SC2086
ours $scene $view "$fw/costmap.hdr" $FARM_OPTS "${sz[@]}" --threads 1 --cost-map "$fw/cost.json" > /dev/null
wcosts=()
for n in "${WINDOWS[@]}"; do
  # shellcheck disable=SC2086
  ours $scene $view "$fw/wmap-$n.hdr" $FARM_OPTS "${sz[@]}" --strategy window --windows "$n" \
    --order backward --clients 1 --client-threads 1 --cost-map "$fw/wcost-$n.json" > /dev/null
  wcosts+=("$fw/wcost-$n.json")
done
"$render" simulate "$fw/cost.json" --clients "$SIM_CLIENTS" \
  --windows "$(IFS=,; echo "${WINDOWS[*]}")" --order backward,forward \
  --window-costs "$(IFS=,; echo "${wcosts[*]}")" > "$out/simulate.txt"
map_rays=$(json_get "$fw/costmap.json" rays.total)

# Full mode: the 64-client question on a picture of the paper's width
# (1024x705), -ab 1 at the defaults, with the window renders' measured
# costs and the server's 6 us a message, at this machine's cost and scaled
# to the paper's sequential time (0.914 h = 3290 s), where the network and
# the server weigh what they weighed for the paper: simulate-1024-own.txt
# and simulate-1024-paper.txt.
if [ "$mode" = full ]; then
  big=(-ab 1 -x 1024 -y 1024)
  ours $scene $view "$fw/big-seq.hdr" "${big[@]}" --threads 1 --cost-map "$fw/big-cost.json" > /dev/null
  bw=()
  for n in 1024 4096 8192 16384; do
    ours $scene $view "$fw/big-w$n.hdr" "${big[@]}" --strategy window --windows "$n" --order forward \
      --clients 1 --client-threads 1 --cost-map "$fw/big-wcost-$n.json" > /dev/null
    bw+=("$fw/big-wcost-$n.json")
  done
  for cost in own paper; do
    scale=(); [ $cost = paper ] && scale=(--sequential-seconds 3290)
    "$render" simulate "$fw/big-cost.json" --clients 8,64 --windows 1024,4096,8192,16384 \
      --order forward,backward,random --server-secs 6e-6 --window-costs "$(IFS=,; echo "${bw[*]}")" \
      "${scale[@]}" > "$out/simulate-1024-$cost.txt"
  done
fi
# sim NAME CLIENTS: the simulated speedup of strategy NAME.
sim() { awk -v n="$1" -v p="$2" '$1 == n && $2 == p { print $3 }' "$out/simulate.txt"; }

# Measured: the sequential render, then each strategy on 2 clients of one
# thread, interleaved, $REPS times.
runs=(seq scanbar)
for e in 5r 5i 20r 20i; do runs+=("static-$e" "static-$e+lb"); done
for n in "${WINDOWS[@]}"; do runs+=("window-$n"); done
declare -A ftimes=()
for rep in $(seq "$REPS"); do
  for r in "${runs[@]}"; do
    args=(--strategy "${r%%-*}" --clients 2 --client-threads 1)
    case $r in
      seq) args=(--threads 1) ;;
      static-*)
        e=${r#static-}; e=${e%+lb}
        by=rays; [ "${e: -1}" = i ] && by=intersections
        lb=off; [ "${r%+lb}" != "$r" ] && lb=on
        args+=(--estimate-rays "${e%?}" --estimate-by $by --balance $lb) ;;
      window-*) args+=(--windows "${r#window-}") ;;
    esac
    # shellcheck disable=SC2086
    ftimes[$r]+=" $(ours $scene $view "$fw/$r.hdr" $FARM_OPTS "${sz[@]}" "${args[@]}")"
  done
done
# shellcheck disable=SC2086
t_seq=$(median ${ftimes[seq]})
# measured R: "rays,speedup" of run R against the sequential one.
measured() {
  # shellcheck disable=SC2086
  awk -v a="$t_seq" -v b="$(median ${ftimes[$1]})" -v r="$(json_get "$fw/$1.json" rays.total)" \
    'BEGIN { printf "%d,%.3f\n", r, a / b }'
}

# Tables 3 and 4: static partitions, without and with load balancing.
header table3.csv "partition,balance,clients,rays,speedup,source"
for part in uniform 5r 5i 20r 20i optimum; do
  for lb in off on; do
    name=static-$part; [ $lb = on ] && name+=+lb
    for p in 2 4 8; do
      row table3.csv "$part" $lb $p "$map_rays" "$(sim "$name" $p)" simulated
    done
    if [ -n "${ftimes[$name]:-}" ]; then
      row table3.csv "$part" $lb 2 "$(measured "$name")" measured
    fi
  done
done
header table4.csv "clients,rays,speedup,source"
row table4.csv 1 "$(json_get "$fw/seq.json" rays.total)" 1 measured
row table4.csv 2 "$(measured static-5i+lb)" measured
for p in 2 4 8; do row table4.csv $p "$map_rays" "$(sim static-5i+lb $p)" simulated; done

# Table 5: scanbar; Table 6: windows.
header table5.csv "clients,rays,speedup,source"
row table5.csv 1 "$(json_get "$fw/seq.json" rays.total)" 1 measured
row table5.csv 2 "$(measured scanbar)" measured
for p in ${SIM_CLIENTS//,/ }; do row table5.csv "$p" "$map_rays" "$(sim scanbar "$p")" simulated; done
header table6.csv "windows,clients,rays,speedup,source"
for n in "${WINDOWS[@]}"; do
  row table6.csv "$n" 2 "$(measured "window-$n")" measured
  for p in ${SIM_CLIENTS//,/ }; do
    row table6.csv "$n" "$p" "$(json_get "$fw/wmap-$n.json" rays.total)" "$(sim "window-${n}b*" "$p")" simulated
  done
done
unset ftimes
