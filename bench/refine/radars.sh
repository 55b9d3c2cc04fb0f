#!/usr/bin/env bash
# bench/refine/radars.sh: `radcam calibrate` of one station whose radar differs from the one a
# model was trained with, and of the same station in hard scenes, by the cascade alone, refined
# at radcam's 0.5 m reflection height and with the height estimated: the plan
# experiments/refine-radars.yaml (read it for the variants and steps), run by `radcam study`.
#
#   bench/refine/radars.sh [RADCAM] [MODEL] [OUT]     (MODEL: a model folder or a shipped name)
#
# Minutes on 2 cores. Every step resumes: run it again after an interruption and it continues;
# OUT/index.md is the table.
set -euo pipefail
radcam="$(realpath "${1:-build/radcam}")" model="${2:-a9-gantry}"
out="$(realpath -m "${3:-out/bench/refine-radars}")"
[ -e "$model" ] && model="$(realpath "$model")"
exec "$radcam" study run refine-radars --out "$out" --set "model=$model" --set "threads=${THREADS:-2}"
