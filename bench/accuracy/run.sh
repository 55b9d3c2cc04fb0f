#!/usr/bin/env bash
# bench/accuracy: the paper's experiment scaled to a CPU. A training set of >= 10,000 samples from
# the default station, test sets T1 (same station, another seed and time window) and T2 (the
# unseen a9-gantry-b) of >= 1,000 samples each, the cascade trained to early stopping (the
# paper's patience of 10 epochs, at most EPOCHS per stage), then the random, static and temporal
# protocols on T1 and T2.
#
#   bench/accuracy/run.sh [RADCAM] [OUT]       (./run bench accuracy)
#
# Hours on a 2-core machine: run it in the background and read OUT/index.md when it is done.
# Scale with the environment: FRAMES (training frames, 30000: the paper's 34,137 samples came
# from its filter; radcam's stations keep 99.9 % of their frames), TEST_FRAMES (2600), EPOCHS
# (per stage, at most, 100), BUDGET_MIN (per stage, 0: none; bound runs by epochs and early
# stopping, so other work on the machine costs time, not accuracy), DECALS (100), THREADS (torch
# threads, 0: the cores other work leaves idle), FREEZE (freeze_rgb_after_epochs, 0: end to end
# as the paper; N: the RGB stream trains N epochs per stage, then its features are cached and
# the remaining epochs run ~10x faster, docs/training.md), TRAIN (the training scenario,
# a9-gantry: the paper's one station; perspectives: EPISODES randomised stations, 400, the frames
# split between them, 44,000 by default since they keep ~70 % of their frames).
# FINE_STAGES (fine_stages, 1: the paper's coarse + fine; 2 adds fine2, trained on the fine
# stage's residuals; raised on a finished model folder, only the new stage trains: copy the
# model folder to another OUT and link its data/ to keep the two-stage model beside it).
# TRAIN_SET (overrides for the training and validation scenario, 'key=value' pairs separated by
# ';', e.g. 'station.camera.focal_length_mm={choice: [16, 25, 35]};station.camera.pose.pitch_deg={uniform: [3, 10]}'
# for the perspectives ranges before commit 0757e3e; a dataset generated under other overrides is
# refused by its fingerprint, so give each its own OUT). TRAIN_OPTIONS (training options for
# `radcam train --set`, 'key=value' pairs separated by ';', e.g. 'camera_turn_deg=[3, 3, 2]').
# RESTART_PAIRS (0: none; N > 0 adds each test set's random protocol with `--restart-pairs N`,
# the cascade's estimate averaged with N opposite pairs of restarts, docs/training.md). REFINE
# (0; 1 adds each test set's random protocol with `--refine`: the fine estimate refined against
# the lower edges of the moving vehicles, docs/refine.md; its other stages are the plain row's).
# T3 is a station of another kind than a9-gantry, which no training set contains: a 6-lane
# motorway in an 800 m left-hand curve, a 16 mm lens on a lower gantry, a steeper view (9.5 deg).
# The temporal protocol applies each decalibration to every test sample, so its stage numbers are
# the static protocol's; its windows add the temporal refinement (one run gives both).
# Every step resumes, so an interrupted run continues when started again.
set -euo pipefail
radcam="$(realpath "${1:-build/radcam}")"
TRAIN="${TRAIN:-a9-gantry}" EPISODES="${EPISODES:-400}"
case "$TRAIN" in
  a9-gantry) default_out=out/bench/accuracy default_frames=30000 ;;
  perspectives) default_out=out/bench/accuracy-stations default_frames=44000 ;;
  *) echo "bench/accuracy: TRAIN=$TRAIN: expected a9-gantry or perspectives" >&2; exit 2 ;;
esac
out="$(realpath -m "${2:-$default_out}")"
FRAMES="${FRAMES:-$default_frames}" TEST_FRAMES="${TEST_FRAMES:-2600}" BUDGET_MIN="${BUDGET_MIN:-0}"
EPOCHS="${EPOCHS:-100}" DECALS="${DECALS:-100}" THREADS="${THREADS:-0}" FREEZE="${FREEZE:-0}"
FINE_STAGES="${FINE_STAGES:-1}"
RESTART_PAIRS="${RESTART_PAIRS:-0}" REFINE="${REFINE:-0}"
last=fine  # the last stage's weights: the model is finished when they are there
[ "$FINE_STAGES" -gt 1 ] && last="fine$FINE_STAGES"
small=(--set sampling.image_width_px=240 --set sampling.image_height_px=150)
set_args() {  # set_args ARRAY 'k=v;k=v': appends --set k=v for each pair to ARRAY
  local -n into="$1"
  local pairs pair
  IFS=';' read -r -a pairs <<<"$2"
  for pair in "${pairs[@]}"; do if [ -n "$pair" ]; then into+=(--set "$pair"); fi; done
}
train_set=() train_options=()
set_args train_set "${TRAIN_SET:-}"
set_args train_options "${TRAIN_OPTIONS:-}"
mkdir -p "$out"
# Every run appends its timings, so a resumed run keeps the earlier runs' (a resumed step takes less).
echo "run-started $(date -u +%F_%H:%M_UTC)" >>"$out/timings.txt"
step() { printf '\n[accuracy %s] %s\n' "$(date -u +%H:%M:%S)" "$*" >&2; }
timed() {  # timed NAME CMD...: runs CMD, appends "NAME seconds" to OUT/timings.txt
  local name="$1" t0=$SECONDS
  shift
  "$@"
  echo "$name $((SECONDS - t0))" >>"$out/timings.txt"
}

step "generate train ($FRAMES frames of $TRAIN), val, T1, T2, T3 ($TEST_FRAMES each)"
if [ "$TRAIN" = a9-gantry ]; then
  timed gen-train "$radcam" generate --scenario a9-gantry --out "$out/data/train" \
    --frames "$FRAMES" --seed 201 "${train_set[@]}" "${small[@]}"
  timed gen-val "$radcam" generate --scenario a9-gantry --out "$out/data/val" --frames 1000 \
    --seed 202 "${train_set[@]}" "${small[@]}"
else
  timed gen-train "$radcam" generate --scenario perspectives --out "$out/data/train" \
    --frames $((FRAMES / EPISODES)) --seed 211 --set "sampling.episodes=$EPISODES" "${train_set[@]}" "${small[@]}"
  # 20 validation stations of 65 frames: ~1,000 samples, as the one-station run's validation.
  timed gen-val "$radcam" generate --scenario perspectives --out "$out/data/val" --frames 65 \
    --seed 212 --set sampling.episodes=20 "${train_set[@]}" "${small[@]}"
fi
timed gen-T1 "$radcam" generate --scenario a9-gantry --out "$out/data/T1" --frames "$TEST_FRAMES" \
  --seed 203 --set traffic.warmup_s=900 "${small[@]}"
timed gen-T2 "$radcam" generate --scenario a9-gantry-b --out "$out/data/T2" --frames "$TEST_FRAMES" \
  --seed 204 "${small[@]}"
another_kind=(--set road.alignment=arc --set road.curve_radius_m=800 --set road.curve_direction=left
  --set road.lanes_per_direction=3 --set traffic.flow_forward_veh_h=3800
  --set traffic.flow_backward_veh_h=3800 --set station.gantry_height_m=7
  --set station.camera.focal_length_mm=16 --set station.camera.pose.pitch_deg=9.5)
timed gen-T3 "$radcam" generate --scenario a9-gantry --out "$out/data/T3" --frames "$TEST_FRAMES" \
  --seed 205 "${another_kind[@]}" "${small[@]}"

if [ ! -f "$out/model/$last.pt" ]; then
  step "train the cascade: early stopping, at most $EPOCHS epochs per stage"
  resume=()
  [ -f "$out/model/coarse/state.yaml" ] && resume=(--resume)
  timed train "$radcam" train --data "$out/data/train" --val "$out/data/val" --out "$out/model" \
    --epochs "$EPOCHS" --budget-minutes "$BUDGET_MIN" --threads "$THREADS" "${resume[@]}" \
    --set "freeze_rgb_after_epochs=$FREEZE" --set "fine_stages=$FINE_STAGES" "${train_options[@]}" |
    tee "$out/train-summary.txt"
fi

rows=()
protocols=(random temporal)
[ "$RESTART_PAIRS" -gt 0 ] && protocols+=(restarts)
[ "$REFINE" -gt 0 ] && protocols+=(refined)
for set in T1 T2 T3; do
  for protocol in "${protocols[@]}"; do
    report="$out/reports/$set-$protocol"
    label="$set $protocol"
    [ "$protocol" = temporal ] && label="$set static + temporal"
    extra=()
    if [ "$protocol" = restarts ]; then
      report="$out/reports/$set-random-restarts$RESTART_PAIRS"
      label="$set random, restart pairs: $RESTART_PAIRS"
      protocol=random extra=(--restart-pairs "$RESTART_PAIRS")
    elif [ "$protocol" = refined ]; then
      report="$out/reports/$set-random-refined"
      label="$set random, refined"
      protocol=random extra=(--refine)
    fi
    rows+=(--report "$label=$report")
    # A report newer than the model is this model's: skip it when resuming (delete it to evaluate again).
    [ "$report/report.json" -nt "$out/model/$last.pt" ] && continue
    step "evaluate $label"
    [ "$protocol" != random ] && extra=(--decalibrations "$DECALS")
    timed "eval-$(basename "$report")" "$radcam" eval --data "$out/data/$set" --model "$out/model" \
      --protocol "$protocol" --out "$report" --threads "$THREADS" "${extra[@]}"
  done
done
"$radcam" compare "${rows[@]}" --out "$out/index.md" --title "bench/accuracy, trained on $TRAIN ($(date -u +%F))"
{
  printf '\n## Set-up\n\nTrained on %s' "$TRAIN"
  [ "$TRAIN" = perspectives ] && printf ' (%s stations)' "$EPISODES"
  [ -n "${TRAIN_SET:-}" ] && printf ', with %s' "$TRAIN_SET"
  [ -n "${TRAIN_OPTIONS:-}" ] && printf '; training options %s' "$TRAIN_OPTIONS"
  [ "$RESTART_PAIRS" -gt 0 ] && printf '; restart pairs: %s in the rows that say so' "$RESTART_PAIRS"
  [ "$REFINE" -gt 0 ] && printf '; the refined rows add the geometric refinement (--refine)'
  printf '. Training frames %s, test frames %s each, at most %s epochs and %s min ' \
    "$FRAMES" "$TEST_FRAMES" "$EPOCHS" "$BUDGET_MIN"
  printf '(0: no budget) per stage, %s fine stage(s), the RGB stream frozen after %s epochs of ' \
    "$FINE_STAGES" "$FREEZE"
  printf 'each (0: never), '
  printf '%s ' "$DECALS"
  printf 'decalibrations (static + temporal: the stage numbers of that row are the static '
  printf 'protocol, the windows its temporal refinement); %s torch threads (0: all); %s cores (%s).\n\n' \
    "$THREADS" "$(nproc)" \
    "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
  printf '| step | wall time, s |\n|---|---|\n'
  awk '$1 == "run-started" {printf "| *run started %s* | |\n", $2; next}
    {printf "| %s | %s |\n", $1, $2}' "$out/timings.txt"
  [ -f "$out/train-summary.txt" ] && { printf '\n```\n'; cat "$out/train-summary.txt"; printf '```\n'; }
} >>"$out/index.md"
cat "$out/index.md" | sed -n '1,/^## /p' | head -n -1
echo "bench/accuracy: $out/index.md"
