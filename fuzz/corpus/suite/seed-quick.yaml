# A suite small enough for a test or a first try (a minute): four frames of the default station,
# two cases of one frame each.
name: quick
description: Two one-frame cases of the default station.
sets:
  - {name: a9, scenario: a9-gantry, seed: 7, episodes: 1, frames: 4,
     set: [sampling.image_width_px=240, sampling.image_height_px=150, traffic.warmup_s=60]}
cases_per_set: 2
frames_per_case: 1
seed: 1
time_limit_s: 60
thresholds: {median_total_deg: 2.0, max_failure_share: 0}
