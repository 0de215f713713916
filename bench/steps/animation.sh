# Sourced by bench/run.sh: the 12-frame walkthrough of the conference room
# (scenes/conference/walk.views) at $FARM_OPTS, $ANIM_SIZE x $ANIM_SIZE,
# on 2 local clients of one thread: frame by frame (one `render --strategy
# window` process per frame, $ANIM_WINDOWS windows, as the paper did) against
# one `--strategy animation` pool of every frame's windows; and, for scale,
# one sequential process rendering every frame on $cores threads.
# Writes animation.csv.
aw=$work/animation
mkdir -p "$aw"
dir=$root/scenes/conference
views=$dir/walk.views
anim=(--clients 2 --client-threads 1 --windows "$ANIM_WINDOWS")
asz=(-x "$ANIM_SIZE" -y "$ANIM_SIZE")
header animation.csv "method,frames,rays,time_s"

frames=0; rays=0; s=$(now)
while read -r line; do
  case $line in '' | '#'*) continue ;; esac
  frames=$((frames + 1))
  f=$aw/frame$frames
  # shellcheck disable=SC2086
  "$render" "$dir/conference.rad" $common $FARM_OPTS "${asz[@]}" $line --strategy window "${anim[@]}" \
    -o "$f.hdr" --stats "$f.json"
  rays=$((rays + $(json_get "$f.json" rays.total)))
done < "$views"
row animation.csv "frame by frame" $frames $rays "$(since "$s")"

s=$(now)
# shellcheck disable=SC2086
"$render" "$dir/conference.rad" $common $FARM_OPTS "${asz[@]}" --views "$views" --strategy animation \
  "${anim[@]}" -o "$aw/pool%03d.hdr" --stats "$aw/pool.json"
row animation.csv "animation pool" "$(json_get "$aw/pool.json" frames)" \
  "$(json_get "$aw/pool.json" rays.total)" "$(since "$s")"

s=$(now)
# shellcheck disable=SC2086
"$render" "$dir/conference.rad" $common $FARM_OPTS "${asz[@]}" --views "$views" --threads "$cores" \
  -o "$aw/seq%03d.hdr" --stats "$aw/seq.json"
row animation.csv "sequential $cores threads" "$(json_get "$aw/seq.json" frames)" \
  "$(json_get "$aw/seq.json" rays.total)" "$(since "$s")"
