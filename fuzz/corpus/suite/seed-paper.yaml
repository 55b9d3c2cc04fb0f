# The paper's test sets as a suite (docs/score.md): T1, the training station (a9-gantry) at
# another seed and time window; T2, the other side of the gantry (a9-gantry-b); single frames at
# the paper's decalibration ranges (tilt and pan +-10, roll +-5 deg), as bench/accuracy's T1 and
# T2 at the network's input size. The thresholds are radcam's own cascade's (docs/results.md)
# with room: a calibrator that meets them is as good as the paper's on these stations.
name: paper
description: The paper's T1 and T2 stations, one frame per case.
sets:
  - {name: T1, scenario: a9-gantry, seed: 203, episodes: 1, frames: 100,
     set: [traffic.warmup_s=900, sampling.image_width_px=240, sampling.image_height_px=150]}
  - {name: T2, scenario: a9-gantry-b, seed: 204, episodes: 1, frames: 100,
     set: [sampling.image_width_px=240, sampling.image_height_px=150]}
cases_per_set: 100
frames_per_case: 1
seed: 1
time_limit_s: 120
thresholds: {median_total_deg: 2.0, p95_total_deg: 6.0, max_failure_share: 0.05}
