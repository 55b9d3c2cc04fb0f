#!/usr/bin/env bash
# The radcam CLI skeleton: help and version succeed; unknown subcommands and options are usage
# errors (exit 2) with a message that names the offending word.
set -u
radcam="$1"
failures=0
check() {  # check DESCRIPTION EXPECTED_RC PATTERN -- ARGS...
  local what="$1" want_rc="$2" pattern="$3"
  shift 4
  local out rc
  out="$("$radcam" "$@" 2>&1)"
  rc=$?
  if [ "$rc" -ne "$want_rc" ]; then
    echo "FAIL: $what: exit $rc, expected $want_rc; output:"; echo "$out"; failures=$((failures + 1))
  elif ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL: $what: output lacks /$pattern/:"; echo "$out"; failures=$((failures + 1))
  else
    echo "ok: $what"
  fi
}
check "--help" 0 "Usage: radcam" -- --help
check "no arguments shows help" 0 "Usage: radcam" --
check "--version" 0 "^radcam [0-9]+\.[0-9]+\.[0-9]+$" -- --version
check "unknown subcommand" 2 "frobnicate" -- frobnicate
check "unknown subcommand hints at --help" 2 "radcam --help" -- frobnicate
check "unknown option" 2 "--no-such-option" -- --no-such-option
check "scenario prints the resolved YAML and extrinsic" 0 "T_camera_radar" -- scenario a9-gantry
check "scenario draws an episode" 0 "# drawn: station.gantry_height_m = " -- scenario perspectives --episode 2
check "scenario --format kitti prints the true extrinsic as a KITTI calib" 0 "^Tr_velo_to_cam: " -- scenario a9-gantry --format kitti
check "scenario --format must be a known form" 2 "--format: nope not in" -- scenario a9-gantry --format nope
check "scenario --set reaches the file" 0 "lanes_per_direction: 3" -- scenario a9-gantry --set road.lanes_per_direction=3
check "scenario --set error names the override" 1 "^radcam: error: --set road.lanes_per_direction=0: road.lanes_per_direction must be in \\[1, 8\\], got 0$" -- scenario a9-gantry --set road.lanes_per_direction=0
check "unknown scenario lists the built-in ones" 1 "built-in: a9-gantry, a9-gantry-b, ego-aimotive, ego-aimotive-night, ego-nuscenes, ego-perspectives, perspectives" -- scenario nope
check "scenario without a name is a usage error" 2 "scenario is required" -- scenario
check "train on CUDA says it is unavailable" 1 "CUDA is not available to this build" -- train --data /nonexistent --val /nonexistent --out /tmp/radcam-cli-test-model --device cuda
check "train without data is a usage error" 2 "--data is required" -- train --val x --out y
check "eval --refine-height takes metres or auto" 1 "--refine-height: expected metres or auto, got '0.5m'" -- eval --data /nonexistent --model a9-gantry --out /tmp/radcam-cli-test-eval --refine --refine-height 0.5m
check "calibrate --refine-height takes metres or auto" 1 "--refine-height: expected metres or auto, got 'high'" -- calibrate --data /nonexistent --model a9-gantry --out /tmp/radcam-cli-test-cal.yaml --refine --refine-height high
check "calibrate --help offers the pan from the motion" 0 "--pan-from-motion" -- calibrate --help
check "a learn command's help comes from radcam-learn" 0 "Usage: radcam train \\[OPTIONS\\]" -- train --help
check "radcam --help lists radcam-learn's commands" 0 "calibrate +Correct a station" -- --help
# radcam hands train, eval, ... to radcam-learn beside it; a radcam copied alone says so.
lone="$(mktemp -d)"
cp "$radcam" "$lone/radcam"
radcam="$lone/radcam" check "a radcam without radcam-learn beside it names the missing file" 1 \
  "'eval' runs in radcam-learn, which could not be started from $lone/radcam-learn" -- eval --help
radcam="$lone/radcam" check "a radcam without radcam-learn still generates" 0 "kitti-radar" -- formats
rm -rf "$lone"
[ "$failures" -eq 0 ]
