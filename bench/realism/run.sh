#!/usr/bin/env bash
# bench/realism: a synthetic ego rig against the real recording of the same rig (ego-rig issue,
# part 6). Imports nuScenes scene-0061 from ../shared/recorded (38 keyframes, ARS408 front radar),
# generates the built-in ego-nuscenes scenario (EPISODES x FRAMES, seed 61), and writes
#   OUT/table.md        detections per frame, in the image per frame, range / azimuth / RCS /
#                       compensated-speed quantiles and the static share, real vs synthetic
#   OUT/histograms.png  their histograms (grey: real, blue: synthetic)
#   OUT/overlay-*.png   one real and one synthetic frame with their detections projected
#
#   bench/realism/run.sh [RADCAM] [OUT]       (./run bench realism; about a minute)
#
# Environment: RECORDED (../shared/recorded), EPISODES (4), FRAMES (40), SET (extra --set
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
real="$out/data/nuscenes" synth="$out/data/ego-nuscenes"
if [ ! -f "$real/frames.csv" ]; then
  step "import nuScenes scene-0061"
  "$radcam" import --from nuscenes "$RECORDED/nuscenes-scene-0061" --out "$real"
fi
sets=(--set "sampling.episodes=$EPISODES" --set "sampling.frames_per_episode=$FRAMES")
IFS=';' read -r -a extra <<<"${SET:-}"
for s in "${extra[@]}"; do [ -n "$s" ] && sets+=(--set "$s"); done
step "generate ego-nuscenes ($EPISODES x $FRAMES frames)"
"$radcam" generate --scenario ego-nuscenes --out "$synth" "${sets[@]}"
step "compare"
"$compare" "$real" "$synth" "$out/histograms.png" "nuScenes scene-0061" "ego-nuscenes" |
  tee "$out/table.md"
first_real="$(awk -F, 'NR == 2 {print $1}' "$real/frames.csv")"
"$radcam" inspect "$real" --frame "$first_real" --overlay "$out/overlay-real.png" >/dev/null
"$radcam" inspect "$synth" --frame e0000-000010 --overlay "$out/overlay-synthetic.png" >/dev/null
echo "bench/realism: $out/table.md, histograms.png, overlay-real.png, overlay-synthetic.png"
