#!/usr/bin/env bash
# bench/roll: is roll in radcam's data, and what lets the network learn it? Coarse-only trainings
# on the same a9-gantry data under five decalibration regimes (a: roll only; b: tilt and pan
# within +-1 deg; c: as b, roll weighted 3x; d: as b, the geodesic loss; e: tilt and pan within
# +-0.3 deg). The plan experiments/roll.yaml (read it for the steps), run by `radcam study`, with
# this script's environment as the plan's variables.
#
#   bench/roll/run.sh [RADCAM] [OUT]       (./run bench roll; an hour or more per experiment)
#
# Scale with the environment: FRAMES (training frames, 3000), VAL_FRAMES (400), EPOCHS (at most,
# per experiment, 40; early stopping after 10 epochs without improvement), THREADS (torch
# threads, 1). Every step resumes, and the trainings continue a folder of this script's earlier
# runs (before 2026-12-22 it took EXPERIMENTS to run some of them; the plan runs all five).
set -euo pipefail
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/roll}")"
exec "$radcam" study run roll --out "$out" --set "frames=${FRAMES:-3000}" \
  --set "val_frames=${VAL_FRAMES:-400}" --set "epochs=${EPOCHS:-40}" --set "threads=${THREADS:-1}"
