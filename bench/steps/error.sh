# Sourced by bench/run.sh: converged references, error against wall time
# (radfarm on 1 thread against rpict, radfarm on every core against
# `rtrace -n`), and radfarm's threads speedup, for each of $SCENES at
# $SIZE x $SIZE. Every comparison is after box reduction to 128x128.
# Writes references.csv and error_time.csv.
header references.csv "scene,comparison,mean_rel,rel_rmse,time_s"
header error_time.csv "scene,mode,program,setting,time_s,mean_rel,rel_rmse,pictures,mean_rel_sd"
for spec in "${SCENES[@]}"; do
  scene=${spec%%:*}; view=${spec##*:}
  ref=$(reference "$scene" "$view" "${REF_OPTS[$scene]:-$REF} -x $REF_SIZE -y $REF_SIZE -ps 1")
  rd=$(dirname "$ref")
  read -r t1 t2 tr < "$rd/times.txt"
  row references.csv "$scene" "radfarm half seed 1 vs half seed 2" "$(figure "$rd/halves.txt" mean_rel_error)" \
    "$(figure "$rd/halves.txt" rel_rmse)" "$(awk -v a="$t1" -v b="$t2" 'BEGIN { print a + b }')"
  row references.csv "$scene" "rpict vs the reference" "$(figure "$rd/rpict.txt" mean_rel_error)" \
    "$(figure "$rd/rpict.txt" rel_rmse)" "$tr"
  row references.csv "$scene" "rpict vs rpict -u+" "$(figure "$rd/rpicts.txt" mean_rel_error)" \
    "$(figure "$rd/rpicts.txt" rel_rmse)" "$tr"
  row references.csv "$scene" "rpict's reference (mean of both) vs the reference" \
    "$(figure "$rd/rpict-mean.txt" mean_rel_error)" "$(figure "$rd/rpict-mean.txt" rel_rmse)" "$tr"
  # rpict's picture against each half, to set beside half against half:
  # were rpict's picture a third sample of the same estimate, each would
  # equal the halves' figure.
  for h in 1 2; do
    compare_ref "$rd/rpict.hdr" "$rd/half$h.hdr" "$work/rpict-half$h-$scene.txt"
    row references.csv "$scene" "rpict vs radfarm half seed $h" \
      "$(figure "$work/rpict-half$h-$scene.txt" mean_rel_error)" \
      "$(figure "$work/rpict-half$h-$scene.txt" rel_rmse)" "$tr"
  done

  # Single thread: radfarm once per seed of $SEEDS (its error is noisy
  # from seed to seed, so the mean over seeds is its figure and the
  # median time its time); rpict at its default -u- $REPS times (its
  # picture is the same every time: one fixed draw of its random table);
  # and, if $RPICT_RANDOM > 0, that many rpict -u+ pictures, independent
  # draws (rpict seeds them with the clock's second) whose mean is
  # rpict's expected error. Every core: radfarm seed 0 and rtrace, $REPS
  # times. Rounds interleave the programs.
  declare -A times=()
  rounds=$(printf '%s\n' "${#SEEDS[@]}" "$REPS" "$RPICT_RANDOM" | sort -n | tail -1)
  for rep in $(seq "$rounds"); do
    for k in "${!SETTINGS[@]}"; do
      s=${SETTINGS[$k]}
      base=$work/$scene-s$k
      if [ "$rep" -le "${#SEEDS[@]}" ]; then
        seed=${SEEDS[$((rep - 1))]}
        # shellcheck disable=SC2086
        times[$k.radfarm1]+=" $(ours "$scene" "$view" "$base-radfarm1-$seed.hdr" $s -x "$SIZE" -y "$SIZE" \
          --threads 1 --seed "$seed")"
      fi
      if [ "$rep" -le "$REPS" ]; then
        # shellcheck disable=SC2086
        times[$k.rpict]+=" $(theirs "$scene" "$view" "$base-rpict.hdr" $s -x "$SIZE" -y "$SIZE")"
        # shellcheck disable=SC2086
        times[$k.radfarmN]+=" $(ours "$scene" "$view" "$base-radfarmN.hdr" $s -x "$SIZE" -y "$SIZE" --threads "$cores")"
        # shellcheck disable=SC2086
        times[$k.rtrace]+=" $(rtrace_image "$scene" "$view" "$base-rtrace.hdr" "$cores" $s -x "$SIZE" -y "$SIZE")"
      fi
      if [ "$rep" -le "$RPICT_RANDOM" ]; then
        new_second
        # shellcheck disable=SC2086
        times[$k.rpictu]+=" $(theirs "$scene" "$view" "$base-rpictu-$rep.hdr" $s -u+ -x "$SIZE" -y "$SIZE")"
      fi
    done
  done
  for k in "${!SETTINGS[@]}"; do
    base=$work/$scene-s$k
    pics=()
    for seed in "${SEEDS[@]}"; do pics+=("$base-radfarm1-$seed.hdr"); done
    # shellcheck disable=SC2086
    row error_time.csv "$scene" single radfarm "${SETTINGS[$k]}" "$(median ${times[$k.radfarm1]})" \
      $(mean_errors "$ref" "${pics[@]}")
    # shellcheck disable=SC2086
    row error_time.csv "$scene" single rpict "${SETTINGS[$k]}" "$(median ${times[$k.rpict]})" \
      $(mean_errors "$ref" "$base-rpict.hdr")
    if [ "$RPICT_RANDOM" -gt 0 ]; then
      # shellcheck disable=SC2046
      distinct_pictures $(seq -f "$base-rpictu-%g.hdr" "$RPICT_RANDOM")
      # shellcheck disable=SC2086
      row error_time.csv "$scene" single "rpict -u+" "${SETTINGS[$k]}" "$(median ${times[$k.rpictu]})" \
        $(mean_errors "$ref" $(seq -f "$base-rpictu-%g.hdr" "$RPICT_RANDOM"))
    fi
    for tag in radfarmN:radfarm rtrace:rtrace; do
      # shellcheck disable=SC2086
      row error_time.csv "$scene" cores "${tag##*:}" "${SETTINGS[$k]}" "$(median ${times[$k.${tag%%:*}]})" \
        $(mean_errors "$ref" "$base-${tag%%:*}.hdr")
    done
  done
  unset times
done
