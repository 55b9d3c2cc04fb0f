# Hard conditions at the default station (docs/score.md): fog, rain, low sun in the morning,
# dusk with the vehicles' lights, dense traffic, and night (last, so that the other sets keep the
# cases they had before it was added), one frame per case at 240x150 and the
# paper's decalibration ranges. No set here is in the paper; the thresholds are the paper
# suite's, so a calibrator that passes it is as good in bad weather as the paper on T1.
name: hard
description: The default station in fog, rain, low sun, at dusk, at night and in dense traffic.
sets:
  - {name: fog, scenario: a9-gantry, seed: 301, episodes: 1, frames: 50,
     set: [environment.weather=fog, sampling.image_width_px=240, sampling.image_height_px=150]}
  - {name: rain, scenario: a9-gantry, seed: 302, episodes: 1, frames: 50,
     set: [environment.weather=rain, sampling.image_width_px=240, sampling.image_height_px=150]}
  - {name: low-sun, scenario: a9-gantry, seed: 303, episodes: 1, frames: 50,
     set: [environment.time_of_day_h=6.5, sampling.image_width_px=240, sampling.image_height_px=150]}
  - {name: dusk, scenario: a9-gantry, seed: 304, episodes: 1, frames: 50,
     set: [environment.time_of_day_h=20.5, sampling.image_width_px=240, sampling.image_height_px=150]}
  - {name: dense, scenario: a9-gantry, seed: 305, episodes: 1, frames: 50,
     set: [traffic.flow_forward_veh_h=7500, traffic.flow_backward_veh_h=7500,
           sampling.image_width_px=240, sampling.image_height_px=150]}
  - {name: night, scenario: a9-gantry, seed: 306, episodes: 1, frames: 50,
     set: [environment.time_of_day_h=23, sampling.image_width_px=240, sampling.image_height_px=150]}
cases_per_set: 50
frames_per_case: 1
seed: 3
time_limit_s: 120
thresholds: {median_total_deg: 2.0, p95_total_deg: 6.0, max_failure_share: 0.05}
