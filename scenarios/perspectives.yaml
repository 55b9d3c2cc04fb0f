# A family of stations for generalisation studies: every episode draws its own road course,
# lane count, gantry height, sensor poses, lens, traffic density and light. The drawn values of
# each episode are recorded with the data.
name: perspectives
description: Randomised gantry stations on 4- to 8-lane motorways, straight and curved.

road:
  alignment: {choice: [straight, arc], weights: [1, 2]}
  length_m: 1400
  curve_radius_m: {uniform: [700, 4000]}
  curve_direction: {choice: [left, right]}
  lanes_per_direction: {uniform_int: [2, 4]}
  lane_width_m: {uniform: [3.5, 3.75]}
  median_width_m: {uniform: [2.0, 4.0]}

traffic:
  # Daytime flows of busy 4- to 8-lane motorways, ~800-1,700 vehicles/h per lane (docs/scenario.md).
  flow_forward_veh_h: {uniform: [2400, 5000]}
  flow_backward_veh_h: {uniform: [2400, 5000]}
  warmup_s: 90

station:
  station_m: {uniform: [400, 500]}
  view: forward
  gantry_height_m: {uniform: [6.5, 9.5]}
  camera:
    # The paper's 25 mm, and the lenses of the real site's public calibrations: 16 mm pitched
    # 12.7 deg, 50 mm pitched 3.4 deg (docs/scenario.md).
    focal_length_mm: {choice: [16, 25, 35, 50]}
    pose:
      lateral_m: {uniform: [-6, -2]}
      height_m: {uniform: [0.5, 1.5]}
      yaw_deg: {normal: [0, 3], min: -8, max: 8}
      pitch_deg: {uniform: [3, 13]}
      roll_deg: {normal: [0, 0.8], min: -3, max: 3}
  radar:
    pose:
      lateral_m: {uniform: [-6, -2]}
      height_m: {uniform: [0.3, 1.2]}
      yaw_deg: {normal: [0, 3], min: -8, max: 8}
      pitch_deg: {uniform: [0, 4]}
      roll_deg: {normal: [0, 0.5], min: -2, max: 2}
    model: {max_range_m: {uniform: [220, 300]}}  # long-range traffic radars of several makes

environment:
  time_of_day_h: {uniform: [7, 18]}
  weather: {choice: [clear, overcast, haze], weights: [3, 2, 1]}
  exposure_ev: {normal: [0, 0.4], min: -1.2, max: 1.2}
  noise_sigma: {uniform: [0.5, 3]}
  blur_px: {choice: [0, 0, 0.5, 1]}

sampling:
  seed: 3
  episodes: 20
  frames_per_episode: 50
  frame_interval_s: 1.0
  supersampling: 3           # rendered 3x per side and box-filtered, like a camera frame scaled down
