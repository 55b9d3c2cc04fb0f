# Whole stations (docs/score.md): a calibrator gets a station's 40 frames at once and answers
# one extrinsic, as a user calibrates a station. T1 and T2 as in the paper suite, and T3, a
# station of another kind (a curve, three lanes, a lower gantry, a wide lens: bench/accuracy's
# T3), 8 decalibrations each.
name: stations
description: Three stations, all their frames per case.
sets:
  - {name: T1, scenario: a9-gantry, seed: 203, episodes: 1, frames: 40,
     set: [traffic.warmup_s=900, sampling.image_width_px=240, sampling.image_height_px=150]}
  - {name: T2, scenario: a9-gantry-b, seed: 204, episodes: 1, frames: 40,
     set: [sampling.image_width_px=240, sampling.image_height_px=150]}
  - {name: T3, scenario: a9-gantry, seed: 205, episodes: 1, frames: 40,
     set: [road.alignment=arc, road.curve_radius_m=800, road.curve_direction=left,
           road.lanes_per_direction=3, traffic.flow_forward_veh_h=3800,
           traffic.flow_backward_veh_h=3800, station.gantry_height_m=7,
           station.camera.focal_length_mm=16, station.camera.pose.pitch_deg=9.5,
           sampling.image_width_px=240, sampling.image_height_px=150]}
cases_per_set: 8
frames_per_case: 0
seed: 2
time_limit_s: 600
thresholds: {median_total_deg: 1.0, p95_total_deg: 3.0, max_failure_share: 0}
