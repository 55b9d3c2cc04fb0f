#!/usr/bin/env bash
# bench/generalisation: the study radcam exists for: one station against randomised
# perspectives, the same frames and epochs, on two unseen stations. The plan
# experiments/generalisation.yaml (read it for the steps), run by `radcam study`, with this
# script's environment as the plan's variables.
#
#   bench/generalisation/run.sh [RADCAM] [OUT]     (./run bench generalisation; hours on 2 cores)
#
# Scale: FRAMES (training frames per model, 10000; the perspectives model's are split over its
# 20 stations), TEST_FRAMES (2600), EPOCHS (per stage, at most, 30; early stopping), DECALS
# (static protocol, 50), THREADS (2). Every step resumes: run it again after an interruption.
# (Before 2026-12-22 this script bounded each stage by minutes, BUDGET_MIN, and could add a
# third model on PERSP_FRAMES frames; the records of docs/experiments/generalisation.md were
# made so.)
set -euo pipefail
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/generalisation}")"
FRAMES="${FRAMES:-10000}"
exec "$radcam" study run generalisation --out "$out" --set "frames=$FRAMES" \
  --set "frames_per_station=$((FRAMES / 20))" --set "test_frames=${TEST_FRAMES:-2600}" \
  --set "epochs=${EPOCHS:-30}" --set "decalibrations=${DECALS:-50}" --set "threads=${THREADS:-2}"
