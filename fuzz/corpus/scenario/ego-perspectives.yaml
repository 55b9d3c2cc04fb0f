# A family of car rigs for generalist models (docs/scenario.md "Ego rigs"): every episode draws
# its own road (arterial to motorway, straight or curved), traffic and parked cars, the camera's
# lens, mounting height and angles, the radar's mounting, range, field of view and 2D flavour
# (z = 0 as nuScenes stores it, or on the reflection plane), the timing between the two, the
# light, and the street lights, signs and buildings beside the road. The two built-in rigs
# (ego-nuscenes, ego-aimotive) lie inside its ranges; traffic keeps left in a quarter of the
# episodes, and some are at night. Not drawn yet: 4D radars (output_3d cannot be drawn with
# zero_z), lens distortion.
name: ego-perspectives
description: Randomised camera and radar rigs on a car in arterial and motorway traffic.

road:
  drive_left: {choice: [false, true], weights: [3, 1]}
  alignment: {choice: [straight, arc], weights: [2, 1]}
  length_m: 2600
  curve_radius_m: {uniform: [600, 3000]}
  curve_direction: {choice: [left, right]}
  lanes_per_direction: {uniform_int: [2, 4]}
  lane_width_m: {uniform: [3.25, 3.75]}
  median_width_m: {uniform: [2.0, 4.0]}
  hard_shoulder_width_m: {uniform: [0.5, 2.5]}
  verge_width_m: {uniform: [3.0, 4.0]}
  outer_barriers: true

traffic:
  flow_forward_veh_h: {uniform: [800, 3500]}
  flow_backward_veh_h: {uniform: [800, 3500]}
  speed_limit_kmh: {choice: [50, 80, 100, 130]}
  step_length_s: 0.05
  warmup_s: 120
  parked_per_km: {choice: [0, 20, 60]}

# From an open motorway to a street lined with buildings: what stands beside the road is where
# most of a car radar's static returns come from.
roadside:
  pole_spacing_m: {choice: [0, 30, 50]}
  signs_per_km: {uniform: [0, 15]}
  building_frontage: {choice: [0, 0.3, 0.6, 0.8]}
  building_setback_min_m: 1
  building_setback_max_m: {uniform: [4, 20]}
  building_height_max_m: {uniform: [10, 40]}
  pole_rcs_dbsm: {uniform: [0, 8]}
  sign_rcs_dbsm: {uniform: [3, 12]}
  building_rcs_dbsm: {uniform: [0, 12]}

station:
  camera:
    width_px: 1920
    height_px: 1080
    pixel_size_um: 3.0
    focal_length_mm: {choice: [4, 6, 8]}   # fx 1333 / 2000 / 2667 px: 71, 51, 39 deg wide
  radar:
    model:
      max_range_m: {uniform: [100, 250]}
      azimuth_fov_deg: {uniform: [30, 120]}
      min_radial_speed_mps: 0
      zero_z: {choice: [true, false]}
      single_detection_length_m: {uniform: [2, 6]}
      multi_detection_spacing_m: {uniform: [1.2, 4]}
      max_detections_per_vehicle: {uniform_int: [2, 8]}
      clutter_mean_per_scan: {uniform: [5, 40]}
      clutter_static_fraction: 0.9

ego:
  enabled: true
  length_m: {uniform: [4.3, 5.2]}
  width_m: {uniform: [1.75, 2.0]}
  height_m: {uniform: [1.4, 1.8]}
  rear_axle_m: {uniform: [0.8, 1.2]}
  desired_speed_kmh: {uniform: [30, 130]}
  depart_m: 100
  depart_lane: {uniform_int: [0, 1]}
  camera_mount:
    x_m: {uniform: [1.2, 2.2]}
    y_m: {uniform: [-0.3, 0.3]}
    z_m: {uniform: [1.1, 1.7]}
    yaw_deg: {normal: [0, 1.5], min: -4, max: 4}
    pitch_deg: {normal: [0, 1.5], min: -4, max: 4}
    roll_deg: {normal: [0, 0.7], min: -2, max: 2}
  radar_mount:
    x_m: {uniform: [3.0, 3.6]}   # the front bumper of the shortest hull is 3.6 m ahead
    y_m: {uniform: [-0.5, 0.5]}
    z_m: {uniform: [0.3, 0.8]}
    yaw_deg: {normal: [0, 1.5], min: -4, max: 4}
    pitch_deg: {normal: [0, 1], min: -3, max: 3}
    roll_deg: {normal: [0, 0.5], min: -2, max: 2}
  camera_delay_s: {uniform: [-0.08, 0.02]}

environment:
  time_of_day_h: {choice: [9, 12, 15, 18, 23], weights: [3, 3, 3, 2, 2]}  # night: the ego's beams
  weather: {choice: [clear, overcast, haze], weights: [3, 2, 1]}
  exposure_ev: {normal: [0, 0.4], min: -1.2, max: 1.2}
  noise_sigma: {uniform: [0.5, 3]}

sampling:
  seed: 81
  episodes: 40
  frames_per_episode: 50
  frame_interval_s: 0.5
  image_width_px: 480
  image_height_px: 270
  supersampling: 2
