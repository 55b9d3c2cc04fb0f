#!/usr/bin/env bash
# bench/generalisation: the study radcam exists for. The same network, the same number of
# training frames and the same budget, trained once on the default station only and once on the
# randomised stations of perspectives.yaml; both evaluated on T2 (the unseen a9-gantry-b) and on
# T3, a station neither saw (a perspectives draw from a seed no training episode used).
#
#   bench/generalisation/run.sh [RADCAM] [OUT]     (./run bench generalisation)
#
# Scale: FRAMES (training frames per model, 10000), TEST_FRAMES (2600), BUDGET_MIN (per stage,
# 10), DECALS (static protocol, 50), THREADS (torch threads, 0: all cores). Every step resumes.
# PERSP_FRAMES (unset: none) adds a third model, trained on that many perspectives frames: the
# randomised stations keep fewer frames through the paper's >= 10 detections filter than the
# default station does (1,760 against 3,074 samples from 8,000 frames), so matching the number
# of training samples rather than frames takes more of them (14,000 for FRAMES=8000).
set -euo pipefail
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/generalisation}")"
FRAMES="${FRAMES:-10000}" TEST_FRAMES="${TEST_FRAMES:-2600}" BUDGET_MIN="${BUDGET_MIN:-10}"
DECALS="${DECALS:-50}" THREADS="${THREADS:-0}"
small=(--set sampling.image_width_px=240 --set sampling.image_height_px=150)
episodes=20 # perspectives.yaml draws 20 stations
mkdir -p "$out"
# Every run appends its timings, so a resumed run keeps the earlier runs' (a resumed step takes less).
echo "run-started $(date -u +%F_%H:%M_UTC)" >>"$out/timings.txt"
step() { printf '\n[generalisation %s] %s\n' "$(date -u +%H:%M:%S)" "$*" >&2; }
timed() {
  local name="$1" t0=$SECONDS
  shift
  "$@"
  echo "$name $((SECONDS - t0))" >>"$out/timings.txt"
}
gen() { timed "gen-$1" "$radcam" generate --out "$out/data/$1" "${@:2}" "${small[@]}"; }

step "generate: default station and perspectives ($FRAMES training frames each), T2, T3"
gen default-train --scenario a9-gantry --frames "$FRAMES" --seed 301
gen default-val --scenario a9-gantry --frames 800 --seed 302
gen persp-train --scenario perspectives --frames $((FRAMES / episodes)) --seed 303
gen persp-val --scenario perspectives --frames $((800 / episodes)) --seed 304
gen T2 --scenario a9-gantry-b --frames "$TEST_FRAMES" --seed 305
# One perspectives episode from a seed no training set used: a station neither model saw.
gen T3 --scenario perspectives --frames "$TEST_FRAMES" --seed 9305 --set sampling.episodes=1
models=(default persp)
if [ -n "${PERSP_FRAMES:-}" ]; then
  gen "persp$PERSP_FRAMES-train" --scenario perspectives --frames $((PERSP_FRAMES / episodes)) \
    --seed 306
  models+=("persp$PERSP_FRAMES")
fi

rows=()
for m in "${models[@]}"; do
  val="$m-val"
  [ "$m" != default ] && val=persp-val
  if [ ! -f "$out/model-$m/fine.pt" ]; then
    step "train on $m ($BUDGET_MIN min per stage)"
    resume=()
    [ -f "$out/model-$m/coarse/state.yaml" ] && resume=(--resume)
    timed "train-$m" "$radcam" train --data "$out/data/$m-train" --val "$out/data/$val" \
      --out "$out/model-$m" --epochs 100 --budget-minutes "$BUDGET_MIN" --threads "$THREADS" \
      "${resume[@]}" |
      tee "$out/train-$m.txt"
  fi
  for set in T2 T3; do
    for protocol in random static; do
      report="$out/reports/$m-$set-$protocol"
      rows+=(--report "trained on $m, $set $protocol=$report")
      # A report newer than its model is this model's: skip it when resuming (delete it to evaluate again).
      [ "$report/report.json" -nt "$out/model-$m/fine.pt" ] && continue
      step "evaluate the $m model, $protocol, on $set"
      extra=()
      [ "$protocol" = static ] && extra=(--decalibrations "$DECALS")
      timed "eval-$m-$set-$protocol" "$radcam" eval --data "$out/data/$set" \
        --model "$out/model-$m" --protocol "$protocol" --out "$report" \
        --threads "$THREADS" "${extra[@]}"
    done
  done
done
"$radcam" compare "${rows[@]}" --out "$out/index.md" --title "bench/generalisation ($(date -u +%F))"
{
  printf '\n## Set-up\n\n%s training frames per model, %s test frames each, %s min per stage; ' \
    "$FRAMES${PERSP_FRAMES:+ (persp$PERSP_FRAMES: $PERSP_FRAMES)}" "$TEST_FRAMES" "$BUDGET_MIN"
  printf '%s cores.\n\n| step | wall time, s |\n|---|---|\n' "$(nproc)"
  awk '$1 == "run-started" {printf "| *run started %s* | |\n", $2; next}
    {printf "| %s | %s |\n", $1, $2}' "$out/timings.txt"
  for m in "${models[@]}"; do
    [ -f "$out/train-$m.txt" ] && { printf '\nTrained on %s:\n\n```\n' "$m"; cat "$out/train-$m.txt"; printf '```\n'; }
  done
} >>"$out/index.md"
sed -n '1,/^## /p' "$out/index.md" | head -n -1
echo "bench/generalisation: $out/index.md"
