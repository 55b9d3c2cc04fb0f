#!/usr/bin/env bash
# bench/ego: what radcam's ego-rig data is worth on the real recording of the same rig (ego-rig
# issue, part 7 (c)): a cascade trained only on the built-in ego-nuscenes scenario, evaluated on
# the whole imported nuScenes scene-0061 (38 keyframes) with the random protocol and the paper's
# decalibration ranges, beside its own synthetic test set; then each drive calibrated from a
# known decalibration (corrections averaged over the drive).
#   data:  train EPISODES x FRAMES (seed 161), val 8 x 50 (seed 162), test 4 x 50 (seed 163)
#   model: OUT/model, the paper's regime, at most EPOCHS per stage with early stopping
#
#   bench/ego/run.sh [RADCAM] [OUT]       (./run bench ego; about 45 minutes on 2 cores)
#
# Environment: RIG (nuscenes: ego-nuscenes against nuScenes scene-0061; aimotive: ego-aimotive
# against the aiMotive night motorway, 50 frames), RECORDED (../shared/recorded), EPISODES (40),
# FRAMES (100), EPOCHS (15), THREADS (2). Every step resumes: run it again after an interruption
# and it continues.
set -euo pipefail
source "$(dirname "$0")/../lib.sh"
step() { bench_step ego "$@"; }
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/ego}")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
RECORDED="$(realpath "${RECORDED:-$root/../shared/recorded}")"
EPISODES="${EPISODES:-40}" FRAMES="${FRAMES:-100}" EPOCHS="${EPOCHS:-15}" THREADS="${THREADS:-2}"
RIG="${RIG:-nuscenes}"
declare -A from=([nuscenes]=nuscenes-scene-0061 [aimotive]=aimotive-motorway-night)
[ -n "${from[$RIG]:-}" ] || { echo "bench/ego: RIG must be nuscenes or aimotive, got '$RIG'" >&2; exit 2; }
mkdir -p "$out/data"
gen() {  # gen NAME SEED EPISODES FRAMES
  step "generate $1 ($3 x $4 frames, seed $2)"
  "$radcam" generate --scenario "ego-$RIG" --out "$out/data/$1" --seed "$2" \
    --set "sampling.episodes=$3" --set "sampling.frames_per_episode=$4" >&2
}
gen train 161 "$EPISODES" "$FRAMES"
gen val 162 8 50
gen test 163 4 50
real="$out/data/$RIG"
if [ ! -f "$real/frames.csv" ]; then
  step "import ${from[$RIG]}"
  "$radcam" import --from "$RIG" "$RECORDED/${from[$RIG]}" --out "$real"
fi
if [ ! -f "$out/model/fine.pt" ]; then
  resume=()
  [ -f "$out/model/coarse/state.yaml" ] && resume=(--resume)
  step "train (at most $EPOCHS epochs per stage)"
  "$radcam" train --data "$out/data/train" --val "$out/data/val" --out "$out/model" \
    --epochs "$EPOCHS" --threads "$THREADS" "${resume[@]}"
fi
rows=()
for set in "$RIG" test; do
  data="$out/data/$set"
  report="$out/reports/$set-random"
  rows+=(--report "$set, ego-$RIG model, random=$report")
  [ -f "$report/report.json" ] && [ "$report/report.json" -nt "$out/model/fine.pt" ] && continue
  step "eval $set (random protocol)"
  "$radcam" eval --data "$data" --model "$out/model" --protocol random --seed 2 --out "$report" \
    --threads "$THREADS"
done
"$radcam" compare "${rows[@]}" --out "$out/index.md" --title "bench/ego ($(date -u +%F))"
# A user calibrating a car: the corrections averaged over the whole drive, from a known
# decalibration of the camera mount (3 / -4 / 2 deg, 5.39 deg in all), on the real scene and on
# the synthetic test set.
for set in "$RIG" test; do
  calib="$out/reports/calibrate-$set.txt"
  [ -f "$calib" ] && [ "$calib" -nt "$out/model/fine.pt" ] && continue
  step "calibrate the $set drive from a 3 / -4 / 2 deg decalibration"
  "$radcam" calibrate --data "$out/data/$set" --model "$out/model" --decalibrate 3,-4,2 \
    --out "$out/reports/calibrate-$set.yaml" --force --threads "$THREADS" >"$calib.tmp"
  mv "$calib.tmp" "$calib"
done
{
  echo
  echo "Calibrating the drive from a 3 / -4 / 2 deg decalibration (radcam calibrate --decalibrate):"
  echo
  for set in "$RIG" test; do
    echo "- $set: $(grep '^error against' "$out/reports/calibrate-$set.txt")"
  done
} >>"$out/index.md"
step "wrote $out/index.md"
