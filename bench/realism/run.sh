#!/usr/bin/env bash
# bench/realism: the synthetic ego rigs against the real recordings of the same rigs (ego-rig
# issue, part 6). Imports nuScenes scene-0061 (38 keyframes, ARS408 front radar) and the aiMotive
# night motorway (50 frames, Smartmicro front radar) from ../shared/recorded, generates the
# built-in ego-nuscenes and ego-aimotive scenarios (EPISODES x FRAMES each, their own seeds), and
# writes
#   OUT/table.md               per set: detections per frame, in the image per frame, range /
#                              azimuth / RCS / moving-speed quantiles and the static share
#   OUT/histograms-SET.png     their histograms (grey: real, blue: synthetic)
#   OUT/overlay-SET-*.png      one real and one synthetic frame with their detections projected
#
#   bench/realism/run.sh [RADCAM] [OUT]       (./run bench realism; about a minute)
#
# Environment: RECORDED (../shared/recorded), SETS ("nuscenes aimotive"), EPISODES (4),
# FRAMES (40), SET (extra --set
# overrides for the synthetic set, ';'-separated, e.g. 'station.radar.model.clutter_mean_per_scan=40').
# Every step resumes.
set -euo pipefail
source "$(dirname "$0")/../lib.sh"
step() { bench_step realism "$@"; }
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/realism}")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
compare="$(dirname "$radcam")/bench/realism/radcam_realism_compare"
RECORDED="$(realpath "${RECORDED:-$root/../shared/recorded}")"
EPISODES="${EPISODES:-4}" FRAMES="${FRAMES:-40}"
mkdir -p "$out"
declare -A from=([nuscenes]=nuscenes-scene-0061 [aimotive]=aimotive-motorway-night)
declare -A label=([nuscenes]="nuScenes scene-0061" [aimotive]="aiMotive motorway night")
sets=(--set "sampling.episodes=$EPISODES" --set "sampling.frames_per_episode=$FRAMES")
IFS=';' read -r -a extra <<<"${SET:-}"
for s in "${extra[@]}"; do [ -n "$s" ] && sets+=(--set "$s"); done
: >"$out/table.md"
for set in ${SETS:-nuscenes aimotive}; do
  real="$out/data/$set" synth="$out/data/ego-$set"
  if [ ! -f "$real/frames.csv" ]; then
    step "import ${label[$set]}"
    "$radcam" import --from "$set" "$RECORDED/${from[$set]}" --out "$real"
  fi
  step "generate ego-$set ($EPISODES x $FRAMES frames)"
  "$radcam" generate --scenario "ego-$set" --out "$synth" "${sets[@]}"
  step "compare ego-$set with ${label[$set]}"
  { "$compare" "$real" "$synth" "$out/histograms-$set.png" "${label[$set]}" "ego-$set"; echo; } |
    tee -a "$out/table.md"
  first_real="$(awk -F, 'NR == 2 {print $1}' "$real/frames.csv")"
  "$radcam" inspect "$real" --frame "$first_real" --overlay "$out/overlay-$set-real.png" >/dev/null
  "$radcam" inspect "$synth" --frame e0000-000010 --overlay "$out/overlay-$set-synthetic.png" \
    >/dev/null
done
echo "bench/realism: $out/table.md, histograms-*.png, overlay-*-real.png, overlay-*-synthetic.png"
