#!/usr/bin/env bash
# bench/precision: does bf16 train as well as fp32? Coarse-stage trainings on the same a9-gantry
# data, fp32 with two seeds (the run-to-run spread) and bf16 with the same two seeds, the same
# epochs each; validation error against epoch and against wall time (docs/experiments/speed.md, "Speed").
#
#   bench/precision/run.sh [RADCAM] [OUT]       (./run bench precision)
#
# Scale with the environment: FRAMES (training frames, 2000), VAL_FRAMES (300), EPOCHS (12),
# THREADS (torch threads, 2), RUNS ("fp32-1 bf16-1 fp32-2 bf16-2"). About 5 minutes per run on
# 2 quiet cores. Every step resumes: run it again after an interruption.
set -euo pipefail
source "$(dirname "$0")/../lib.sh"
step() { bench_step precision "$@"; }
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/precision}")"
FRAMES="${FRAMES:-2000}" VAL_FRAMES="${VAL_FRAMES:-300}" EPOCHS="${EPOCHS:-12}"
THREADS="${THREADS:-2}" RUNS="${RUNS-fp32-1 bf16-1 fp32-2 bf16-2}"
mkdir -p "$out/configs"

step "generate train ($FRAMES frames) and val ($VAL_FRAMES)"
data="$(bench_shared_data "$radcam" "$out" "$FRAMES" "$VAL_FRAMES")"

for run in $RUNS; do
  precision="${run%-*}" seed="${run#*-}"
  printf '# bench/precision run %s\ncompute: {fast_paths: true, precision: %s}\n' "$run" \
    "$precision" >"$out/configs/$run.yaml"
  model="$out/models/$run"
  [ -f "$model/coarse.pt" ] && continue
  step "run $run: coarse only, $precision, seed $seed"
  resume=()
  [ -f "$model/coarse/state.yaml" ] && resume=(--resume)
  "$radcam" train --data "$data/train" --val "$data/val" --out "$model" --stage coarse \
    --config "$out/configs/$run.yaml" --epochs "$EPOCHS" --threads "$THREADS" --seed "$seed" \
    "${resume[@]}"
done

{
  printf '# bench/precision (%s)\n\nCoarse-only trainings on %s training and %s validation ' \
    "$(date -u +%F)" "$FRAMES" "$VAL_FRAMES"
  printf 'frames of a9-gantry at 240x150, %s torch threads. Validation mean total error (deg) ' \
    "$THREADS"
  printf 'per epoch, and the cumulative wall time of the epochs (s).\n\n| epoch |'
  for run in $RUNS; do printf ' %s deg | %s s |' "$run" "$run"; done
  printf '\n|---|'
  for run in $RUNS; do printf -- '---|---|'; done
  printf '\n'
  for ((e = 1; e <= EPOCHS; e++)); do
    printf '| %d |' "$e"
    for run in $RUNS; do
      log="$out/models/$run/coarse/log.csv"
      awk -F, -v e="$e" 'NR > 1 { t += $9 } NR > 1 && $1 == e { printf " %.2f | %.0f |", $7, t; found = 1 }
        END { if (!found) printf " | |" }' "$log" 2>/dev/null || printf ' | |'
    done
    printf '\n'
  done
  printf '\n![Validation total error against epoch and wall time](precision_curves.svg)\n'
} >"$out/index.md"

# The picture: validation total error against epoch (left) and cumulative wall seconds (right).
{
  W=880 H=320 P=50 top=8
  colours=("#1f77b4" "#d62728" "#aec7e8" "#ff9896")
  max_t=$(for run in $RUNS; do awk -F, 'NR > 1 { t += $9 } END { print t }' \
    "$out/models/$run/coarse/log.csv" 2>/dev/null; done | sort -g | tail -1)
  printf '<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">\n' $W $H
  printf '<rect width="100%%" height="100%%" fill="white"/>\n'
  half=$((W / 2))
  for x0 in 0 $half; do
    printf '<rect x="%d" y="10" width="%d" height="%d" fill="none" stroke="black"/>\n' $((x0 + P)) $((half - P - 10)) $((H - P - 10))
    for tick in 0 2 4 6 8; do
      printf '<text x="%d" y="%s" text-anchor="end">%s</text>\n' $((x0 + P - 6)) \
        "$(awk -v t=$top -v h=$H -v p=$P -v v=$tick 'BEGIN{printf "%.1f", h - p - (h - p - 10) * v / t + 4}')" $tick
    done
  done
  k=0
  for run in $RUNS; do
    log="$out/models/$run/coarse/log.csv"
    [ -f "$log" ] || continue
    for axis in epoch time; do
      x0=0 && [ $axis = time ] && x0=$half
      points=$(awk -F, -v w=$half -v h=$H -v p=$P -v t=$top -v n="$EPOCHS" -v mt="$max_t" -v x0=$x0 -v axis=$axis \
        'NR > 1 { s += $9; r = $7 > t ? t : $7; x = axis == "epoch" ? $1 / n : s / mt
                  printf "%.1f,%.1f ", x0 + p + (w - p - 10) * x, h - p - (h - p - 10) * r / t }' "$log")
      printf '<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>\n' "${colours[$k]}" "$points"
    done
    printf '<text x="%d" y="%d" fill="%s">%s</text>\n' $((half - 90)) $((30 + 16 * k)) "${colours[$k]}" "$run"
    k=$((k + 1))
  done
  printf '<text x="%d" y="%d">validation total error, 0 .. %s deg, against epoch (1 .. %s)</text>\n' $P $((H - 15)) $top "$EPOCHS"
  printf '<text x="%d" y="%d">... against wall time (0 .. %.0f s)</text>\n' $((half + P)) $((H - 15)) "$max_t"
  printf '</svg>\n'
} >"$out/precision_curves.svg"
step "wrote $out/index.md and $out/precision_curves.svg"
