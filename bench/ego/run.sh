#!/usr/bin/env bash
# bench/ego: what radcam's ego-rig data is worth on the real recording of the same rig (ego-rig
# issue, part 7 (c)): the plan experiments/ego.yaml (read it for the steps), run by `radcam
# study`, with this script's environment as the plan's variables.
#
#   bench/ego/run.sh [RADCAM] [OUT]       (./run bench ego; about 15 minutes alone on 2 cores)
#
# Environment: RIG (nuscenes: ego-nuscenes against nuScenes scene-0061; aimotive: ego-aimotive
# against the aiMotive night motorway, 50 frames), RECORDED (../shared/recorded), EPISODES (40),
# FRAMES (100), EPOCHS (15), THREADS (2). Every step resumes: run it again after an interruption
# and it continues (the plan's runner skips the steps that finished).
set -euo pipefail
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/ego}")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
RECORDED="$(realpath "${RECORDED:-$root/../shared/recorded}")"
RIG="${RIG:-nuscenes}"
profile=()
case "$RIG" in
  nuscenes) ;;
  aimotive) profile=(--profile aimotive) ;;
  *) echo "bench/ego: RIG must be nuscenes or aimotive, got '$RIG'" >&2; exit 2 ;;
esac
exec "$radcam" study run ego --out "$out" "${profile[@]}" --set "recorded=$RECORDED" \
  --set "episodes=${EPISODES:-40}" --set "frames=${FRAMES:-100}" --set "epochs=${EPOCHS:-15}" \
  --set "threads=${THREADS:-2}"
