#!/usr/bin/env bash
# bench/scaling: how generation time grows with the number of frames and with traffic density,
# and how training time grows with the dataset size. Prints a table per question (wall seconds of
# whole radcam processes at 240x150, so start-up, SUMO warm-up and loading count).
#
#   bench/scaling/run.sh [RADCAM] [OUT]     (./run bench scaling; about 10 minutes on 2 cores)
set -euo pipefail
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/scaling}")"
rm -rf "$out"
mkdir -p "$out"
small=(--set sampling.image_width_px=240 --set sampling.image_height_px=150)
seconds() {  # seconds CMD...: wall time of CMD in seconds (two decimals), its output to a log
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >>"$out/log.txt" 2>&1
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.2f", b - a}'
}
{
  echo "# bench/scaling ($(date -u +%F), $(nproc) cores)"
  echo
  echo "## Generation against frames (a9-gantry, 2600 vehicles/h per carriageway)"
  echo
  echo "| frames | wall s | frames/s |"
  echo "|---|---|---|"
  for n in 100 400 1600; do
    s=$(seconds "$radcam" generate --scenario a9-gantry --out "$out/frames-$n" --frames "$n" \
      --seed 1 "${small[@]}")
    awk -v n="$n" -v s="$s" 'BEGIN {printf "| %d | %.1f | %.1f |\n", n, s, n / s}'
  done
  echo
  echo "## Generation against traffic density (400 frames)"
  echo
  echo "| vehicles/h per carriageway | wall s | frames/s |"
  echo "|---|---|---|"
  for flow in 1000 2600 4500; do
    s=$(seconds "$radcam" generate --scenario a9-gantry --out "$out/flow-$flow" --frames 400 \
      --seed 1 "${small[@]}" --set traffic.flow_forward_veh_h="$flow" \
      --set traffic.flow_backward_veh_h="$flow")
    awk -v f="$flow" -v s="$s" 'BEGIN {printf "| %d | %.1f | %.1f |\n", f, s, 400 / s}'
  done
  echo
  echo "## Training against dataset size (2 epochs of the cascade, coarse + fine)"
  echo
  echo "| training frames | samples | wall s | s per 1,000 samples per epoch and stage |"
  echo "|---|---|---|---|"
  "$radcam" generate --scenario a9-gantry --out "$out/val" --frames 100 --seed 2 "${small[@]}" \
    >>"$out/log.txt" 2>&1
  for n in 100 400 1600; do
    s=$(seconds "$radcam" train --data "$out/frames-$n" --val "$out/val" --out "$out/model-$n" \
      --epochs 2)
    samples=$(grep -oE '^coarse: .*samples' "$out/log.txt" | tail -1 | grep -oE '[0-9]+/[0-9]+ samples' | cut -d/ -f1)
    awk -v n="$n" -v m="$samples" -v s="$s" \
      'BEGIN {printf "| %d | %d | %.1f | %.1f |\n", n, m, s, 1000 * s / (4 * m)}'
  done
} | tee "$out/index.md"
