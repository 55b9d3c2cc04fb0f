# Drives (docs/score.md): nuScenes' front camera and ARS408 radar on a car in a city street that
# keeps left (the built-in ego-nuscenes scenario, the seed of models/ego-nuscenes' test set).
# Every frame has its own extrinsic (the camera and the radar see at other times while the car
# moves); a case is 10 consecutive keyframes (5 s) under one decalibration, and the answer is
# the case's first frame's extrinsic.
name: ego-nuscenes
description: A nuScenes-like car rig, 10 keyframes per case.
sets:
  - {name: city, scenario: ego-nuscenes, seed: 163, episodes: 4, frames: 50}
cases_per_set: 20
frames_per_case: 10
seed: 3
time_limit_s: 300
thresholds: {median_total_deg: 1.5, p95_total_deg: 4.0, max_failure_share: 0.1}
