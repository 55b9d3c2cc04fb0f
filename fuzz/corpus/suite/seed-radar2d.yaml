# A 2D radar (docs/score.md): the default station and its unseen other side with a radar that
# stores no elevation (z = 0 in the radar frame, as nuScenes' radars do), one frame per case.
name: radar2d
description: T1 and T2 with a radar that reports no elevation.
sets:
  - {name: T1-2d, scenario: a9-gantry, seed: 203, episodes: 1, frames: 100,
     set: [traffic.warmup_s=900, station.radar.model.zero_z=true,
           sampling.image_width_px=240, sampling.image_height_px=150]}
  - {name: T2-2d, scenario: a9-gantry-b, seed: 204, episodes: 1, frames: 100,
     set: [station.radar.model.zero_z=true, sampling.image_width_px=240,
           sampling.image_height_px=150]}
cases_per_set: 100
frames_per_case: 1
seed: 1
time_limit_s: 120
thresholds: {median_total_deg: 2.0, p95_total_deg: 6.0, max_failure_share: 0.05}
