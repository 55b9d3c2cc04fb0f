# The rig of nuScenes' CAM_FRONT + RADAR_FRONT on a car that SUMO drives through its traffic
# (docs/scenario.md "Ego rigs"). Mounting, intrinsics and timing from the calibration of nuScenes
# scene-0061 (v1.0-mini/calibrated_sensor.json, sample_data.json of the recording radcam is
# measured on; the data itself is not part of radcam):
#   CAM_FRONT  translation 1.701 / 0.016 / 1.511 m, looking 0.33 deg left and 0.32 deg down,
#              fx = fy = 1266.42 px, cx 816.27, cy 491.51 px at 1600x900, no distortion;
#   RADAR_FRONT (Continental ARS408-21) 3.412 / 0 / 0.5 m, yawed 0.2 deg left; nuScenes stores
#              its detections in 2D: z = 0 in the radar frame;
#   camera minus radar time over the 38 keyframes: -72 ... +1.5 ms, median -37 ms;
#   ego speed 2-9 m/s (urban Singapore).
# Roads are radcam's own kinds (a two-lane arterial here, traffic keeping left as in Singapore),
# lined with parked cars, street lights, signs and buildings; junctions and urban grids are not
# modelled yet.
name: ego-nuscenes
description: nuScenes' front camera and ARS408 front radar on a car in arterial traffic.

road:
  drive_left: true           # Singapore keeps left, as scene-0061 shows (kerb and parking on the left)
  alignment: straight
  length_m: 2400
  lanes_per_direction: 2
  lane_width_m: 3.5
  inner_edge_strip_m: 0.5
  median_width_m: 2.0
  median_barrier: true
  hard_shoulder_width_m: 0.5
  verge_width_m: 3.5         # parking along the kerb, inside the barrier
  outer_barriers: true       # the kerb-side barriers (and the static returns on them)

traffic:
  flow_forward_veh_h: 1400
  flow_backward_veh_h: 1400
  speed_limit_kmh: 50
  step_length_s: 0.05
  warmup_s: 120
  parked_per_km: 60          # per side: a car's radar sees mostly static things
  classes:                   # city speeds (scene-0061's moving targets: median 3.5 m/s)
    car: {desired_speed_kmh: 30, desired_speed_sd_kmh: 10, max_speed_kmh: 120}
    van: {desired_speed_kmh: 28, desired_speed_sd_kmh: 8, max_speed_kmh: 110}
    truck: {desired_speed_kmh: 25, desired_speed_sd_kmh: 6, max_speed_kmh: 90}
    truck_trailer: {desired_speed_kmh: 25, desired_speed_sd_kmh: 6, max_speed_kmh: 90}
    bus: {desired_speed_kmh: 25, desired_speed_sd_kmh: 6, max_speed_kmh: 90}

# Singapore's One North as scene-0061 shows it: street lights, signs and buildings a few metres
# beyond the kerb on both sides, which is where most of the ARS408's static returns come from.
roadside:
  pole_spacing_m: 30
  signs_per_km: 10
  building_frontage: 0.6
  building_setback_min_m: 1
  building_setback_max_m: 10
  building_height_min_m: 6
  building_height_max_m: 30
  pole_rcs_dbsm: 3
  sign_rcs_dbsm: 6
  building_rcs_dbsm: 5

station:
  camera:
    width_px: 1600
    height_px: 900
    fx_px: 1266.417203046554
    fy_px: 1266.417203046554
    cx_px: 816.2670197447984
    cy_px: 491.50706579294757
  radar:
    model:
      # ARS408-21 (Continental's data sheet): far scan 250 m within +-9 deg, near scan 70 m
      # within +-45 deg (+-60 deg to 20 m); range resolution 0.39 m near, azimuth resolution
      # 3.2 deg near. One field of view stands for both scans: 100 deg wide, Pd 0.5 for 10 m^2
      # at 110 m, which puts the detections' ranges where scene-0061's are (bench/realism).
      max_range_m: 110
      azimuth_fov_deg: 100
      range_resolution_m: 0.39
      azimuth_resolution_deg: 3.2
      min_radial_speed_mps: 0   # a car's radar reports static things too
      zero_z: true
      # At car height a car is a large, near target: several reflections along its body.
      single_detection_length_m: 2.0
      multi_detection_spacing_m: 1.2
      max_detections_per_vehicle: 8
      # Kerbs, posts, trees and the median barrier: static returns beside the roadside objects'.
      clutter_mean_per_scan: 15
      clutter_static_fraction: 0.9
      clutter_rcs_mean_dbsm: 5
      # The ARS408 classifies each cluster (nuScenes' dyn_prop): moving, stationary, oncoming...
      dynamic_property: true

ego:
  enabled: true
  length_m: 4.9
  width_m: 1.9
  height_m: 1.6
  rear_axle_m: 1.0
  desired_speed_kmh: {uniform: [15, 50]}
  depart_m: 100
  depart_lane: {choice: [0, 1]}
  camera_mount: {x_m: 1.7008, y_m: 0.0159, z_m: 1.5110, yaw_deg: 0.325, pitch_deg: 0.323, roll_deg: -0.046}
  radar_mount: {x_m: 3.412, y_m: 0.0, z_m: 0.5, yaw_deg: 0.2, pitch_deg: 0, roll_deg: 0}
  camera_delay_s: {uniform: [-0.072, 0.0015]}

environment:
  time_of_day_h: 11
  weather: {choice: [clear, overcast]}

sampling:
  seed: 61
  episodes: 4
  frames_per_episode: 100
  frame_interval_s: 0.5      # nuScenes' keyframes are 2 Hz
  # The network's input size (the camera rescaled, as the real images are for the network);
  # --set sampling.image_width_px=1600 image_height_px=900 for full-size export.
  image_width_px: 480
  image_height_px: 270
  supersampling: 3
