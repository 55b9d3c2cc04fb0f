# Drives (docs/score.md): aiMotive's distorted front camera and Smartmicro 4D radar on a car on a
# motorway at dusk (the built-in ego-aimotive scenario, the seed of models/ego-aimotive's test
# set). Every frame has its own extrinsic; a case is 10 consecutive frames under one
# decalibration, and the answer is the case's first frame's extrinsic.
name: ego-aimotive
description: An aiMotive-like car rig, 10 frames per case.
sets:
  - {name: motorway, scenario: ego-aimotive, seed: 163, episodes: 4, frames: 50}
cases_per_set: 20
frames_per_case: 10
seed: 3
time_limit_s: 300
thresholds: {median_total_deg: 1.5, p95_total_deg: 4.0, max_failure_share: 0.1}
