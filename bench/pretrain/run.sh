#!/usr/bin/env bash
# bench/pretrain: what radcam's synthetic pretraining is worth on real sensors: each recorded
# set split by time, (a) from scratch on its first part, (b) the synthetic model fine-tuned on
# it, (c) the synthetic model as it is, all tested on the rest. The plan
# experiments/pretrain.yaml (read it for the steps), run by `radcam study`, with this script's
# environment as the plan's variables.
#
#   bench/pretrain/run.sh [RADCAM] [OUT]       (./run bench pretrain; minutes on 2 cores)
#
# Environment: MODEL (the synthetic model: a shipped name or a model folder; default
# ego-nuscenes), RECORDED (../shared/recorded), EPOCHS (per stage, 30), SAMPLES (decalibrated
# samples of each real frame per epoch, 20), DECALS (static protocol, 50), THREADS (2). Every step resumes: run it again after an interruption. (Before 2026-12-22
# the default MODEL was the accuracy benchmark's folder; the records name the model they used.)
set -euo pipefail
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/pretrain}")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
model="${MODEL:-ego-nuscenes}"
[ -e "$model" ] && model="$(realpath "$model")"
exec "$radcam" study run pretrain --out "$out" --set "model=$model" \
  --set "recorded=$(realpath "${RECORDED:-$root/../shared/recorded}")" \
  --set "epochs=${EPOCHS:-30}" --set "samples_per_frame=${SAMPLES:-20}" --set "decalibrations=${DECALS:-50}" --set "threads=${THREADS:-2}"
