#!/usr/bin/env bash
# bench/refine/radars.sh: `radcam calibrate` of one station (a9-gantry as T1: seed 203, 100
# frames at 240x150) whose radar differs from the one a model was trained with, from a 5.35 deg
# decalibration (tilt 3, pan -4, roll 2), by the cascade alone, refined with radcam's 0.5 m
# reflection height, and refined with the height estimated (--refine-height auto); and the same
# station in hard scenes (low sun, dusk, rain, dense traffic). Prints one Markdown row per
# variant: total error, degrees (and the height the refinement used).
#
#   bench/refine/radars.sh [RADCAM] [MODEL] [OUT]     (MODEL: a model folder or a shipped name)
#
# Minutes on 2 cores. Every step resumes (delete OUT/NAME-*.yaml to run one again).
set -euo pipefail
radcam="$(realpath "${1:-build/radcam}")" model="${2:-out/demo/model}"
out="$(realpath -m "${3:-out/bench/refine-radars}")"
mkdir -p "$out"
common=(--scenario a9-gantry --seed 203 --frames 100 --set traffic.warmup_s=900
  --set sampling.image_width_px=240 --set sampling.image_height_px=150)
declare -A variant=(
  [default]=""
  [h1.0]="station.radar.model.reflection_height_m=1.0"
  [h0.2]="station.radar.model.reflection_height_m=0.2"
  [clutter20]="station.radar.model.clutter_mean_per_scan=20"
  [multi]="station.radar.model.single_detection_length_m=2 station.radar.model.multi_detection_spacing_m=1.5 station.radar.model.max_detections_per_vehicle=6"
  [radar2d]="station.radar.model.zero_z=true"
  [lowsun]="environment.time_of_day_h=6.5"
  [dusk]="environment.time_of_day_h=20.5"
  [rain]="environment.weather=rain"
  [dense]="traffic.flow_forward_veh_h=7500 traffic.flow_backward_veh_h=7500"
)
declare -A label=(
  [default]="radcam's default radar (0.5 m)"
  [h1.0]="reflections 1.0 m above the road"
  [h0.2]="reflections 0.2 m above the road"
  [clutter20]="10x the clutter (20 false detections a scan)"
  [multi]="several detections per car (up to 6, every 1.5 m)"
  [radar2d]="a 2D radar storing z = 0 (as nuScenes')"
  [lowsun]="low sun (6:30, long shadows)"
  [dusk]="dusk (20:30, the vehicles' lights)"
  [rain]="rain"
  [dense]="dense traffic (7,500 vehicles/h per carriageway)"
)
total() { grep -o 'corrected tilt.*total [0-9.]*' "$1" | grep -o 'total [0-9.]*$' | cut -d' ' -f2; }
lowered() { grep -o 'lowered [0-9.]* m' "$1" | tail -n 1 | cut -d' ' -f2; }
echo "| station's radar | cascade | refined at 0.5 m | refined, height estimated |"
echo "|---|---|---|---|"
for k in default h1.0 h0.2 clutter20 multi radar2d lowsun dusk rain dense; do
  sets=()
  for s in ${variant[$k]}; do sets+=(--set "$s"); done
  # generate resumes an interrupted set and writes nothing for a finished one.
  "$radcam" generate "${common[@]}" "${sets[@]}" --out "$out/$k" >"$out/gen-$k.log" 2>&1
  for how in cascade 0.5 auto; do
    [ -f "$out/$k-$how.yaml" ] && continue
    refine=()
    [ "$how" != cascade ] && refine=(--refine --refine-height "$how")
    "$radcam" calibrate --data "$out/$k" --model "$model" --decalibrate 3,-4,2 "${refine[@]}" \
      --threads 2 --force --out "$out/$k-$how.yaml" >"$out/cal-$k-$how.log" 2>&1
  done
  echo "| ${label[$k]} | $(total "$out/cal-$k-cascade.log") | $(total "$out/cal-$k-0.5.log") |" \
    "$(total "$out/cal-$k-auto.log") (height $(lowered "$out/cal-$k-auto.log") m) |"
done
