#!/usr/bin/env bash
# bench/real: radcam's synthetic models on the recorded sets as they are (real-data issue, part 3).
# Both sets of ../shared/recorded (nuScenes scene-0061, 38 keyframes, ARS408 front radar; aiMotive
# motorway at night, 50 frames, Smartmicro front radar) are imported whole and evaluated with the
# random and the static protocol by each synthetic model given; the report counts the samples
# the trust check flags (corrections outside the trained range) and shows overlays. No
# fine-tuning here: bench/pretrain measures that.
#
#   bench/real/run.sh [RADCAM] [OUT]       (./run bench real)
#
# Environment: MODELS ("LABEL=DIR ...": the synthetic model folders; default the demo's,
# out/demo/model, and the accuracy benchmark's, out/bench/accuracy/model, where they exist),
# RECORDED (../shared/recorded), DECALS (static protocol, 50), THREADS (2). Minutes on 2 cores.
# Every step resumes (a report newer than its model is kept).
set -euo pipefail
source "$(dirname "$0")/../lib.sh"
step() { bench_step real "$@"; }
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/real}")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
RECORDED="$(realpath "${RECORDED:-$root/../shared/recorded}")"
DECALS="${DECALS:-50}" THREADS="${THREADS:-2}"
if [ -z "${MODELS:-}" ]; then
  MODELS=""
  [ -f "$root/out/demo/model/fine.pt" ] && MODELS+="demo=$root/out/demo/model "
  [ -f "$root/out/bench/accuracy/model/fine.pt" ] && MODELS+="accuracy=$root/out/bench/accuracy/model"
fi
[ -n "${MODELS// /}" ] || { echo "bench/real: no model (run ./run demo, or set MODELS)" >&2; exit 1; }
mkdir -p "$out/data"

declare -A from=([nuscenes]=nuscenes-scene-0061 [aimotive]=aimotive-motorway-night)
rows=()
for set in nuscenes aimotive; do
  data="$out/data/$set"
  if [ ! -f "$data/frames.csv" ]; then
    step "import $set"
    "$radcam" import --from "$set" "$RECORDED/${from[$set]}" --out "$data"
  fi
  for entry in $MODELS; do
    label="${entry%%=*}" model="$(realpath "${entry#*=}")"
    [ -f "$model/fine.pt" ] || { echo "bench/real: no cascade at $model" >&2; exit 1; }
    for protocol in random static; do
      report="$out/reports/$set-$label-$protocol"
      rows+=(--report "$set, $label model, $protocol=$report")
      [ -f "$report/report.json" ] && [ "$report/report.json" -nt "$model/fine.pt" ] && continue
      step "$set, $label model: $protocol protocol"
      extra=()
      [ "$protocol" = static ] && extra=(--decalibrations "$DECALS")
      "$radcam" eval --data "$data" --model "$model" --protocol "$protocol" --out "$report" \
        --threads "$THREADS" "${extra[@]}"
    done
  done
done
"$radcam" compare "${rows[@]}" --out "$out/index.md" --title "bench/real ($(date -u +%F))"
printf '\nModels: %s. Whole sets (nuScenes 38 keyframes, aiMotive 50 frames); static protocol %s decalibrations.\n' \
  "$MODELS" "$DECALS" >>"$out/index.md"
step "wrote $out/index.md"
