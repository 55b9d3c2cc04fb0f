# ego-aimotive at night, as its recording is: the rig of aiMotive's night-motorway recording, the
# front camera F_MIDLONGRANGECAM_CL
# (1280x704, OpenCV pinhole with 5 distortion coefficients) and the Smartmicro front long-range
# radar F_LRR_C on a car that SUMO drives through motorway traffic (docs/scenario.md "Ego rigs").
# Mounting and intrinsics from the recording's sensor/calibration/calibration.json (the data
# itself is not part of radcam):
#   camera: fx 1170.80, fy 1001.18, cx 640, cy 352 px; k1 -0.30074, k2 0.08419, p1 0.0020349,
#           p2 0.00060971, k3 0; pos_meter 1.9311 / 0.1072 / 1.2488, looking 1.278 deg right and
#           0.491 deg up (yaw_pitch_roll_deg 1.278, 0.491, -0.416 in aiMotive's own signs);
#   radar:  pos_meter 3.8126 / -0.0024 / 0.3656, 0.70 deg right, 0.85 deg down, rolled 0.12 deg
#           (from RT_body_from_sensor); field_of_view_deg 120; it reports elevation, so the
#           radar model measures it (a 4D radar, output_3d with 1 deg of elevation noise).
# The camera-to-radar time offset is not given (frames are synchronised keyframes at 15 Hz): 0.
# Night as recorded: the sun well below the horizon, the ego's low beams lighting the road ahead
# (render ego_headlights), the other cars' head and rear lights, and the recording's strong
# sensor noise. A model trained on it did no better on the real night recording than the one
# trained at dusk (ego-aimotive): docs/experiments/ego-rigs.md, "Roadside structures ... night".
name: ego-aimotive-night
description: aiMotive's front camera and Smartmicro front radar on a car in motorway traffic at night.

road:
  alignment: straight
  length_m: 4000
  lanes_per_direction: 3
  lane_width_m: 3.75
  inner_edge_strip_m: 0.75
  median_width_m: 3.0
  median_barrier: true
  hard_shoulder_width_m: 2.5
  verge_width_m: 1.5
  outer_barriers: true

traffic:
  flow_forward_veh_h: {uniform: [1500, 3500]}
  flow_backward_veh_h: {uniform: [1500, 3500]}
  speed_limit_kmh: 130
  step_length_s: 0.05
  warmup_s: 120

station:
  camera:
    width_px: 1280
    height_px: 704
    fx_px: 1170.7994384765625
    fy_px: 1001.1844482421875
    cx_px: 640
    cy_px: 352
    distortion: [-0.30073606967926025, 0.08419033139944077, 0.002034867648035288, 0.0006097130244597793, 0]
  radar:
    model:
      # calibration.json gives field_of_view_deg 120, but the recording's targets lie within
      # +-8 deg (10-90 %) and +-20 deg at most: the long-range mode's view (bench/realism).
      max_range_m: 150
      azimuth_fov_deg: 36
      output_3d: true
      elevation_sigma_deg: 1.0
      min_radial_speed_mps: 0   # a car's radar reports static things too
      single_detection_length_m: 3.0
      multi_detection_spacing_m: 2.0
      max_detections_per_vehicle: 6
      clutter_mean_per_scan: 35
      clutter_rcs_mean_dbsm: 2
      clutter_static_fraction: 0.9

ego:
  enabled: true
  length_m: 4.9
  width_m: 1.9
  height_m: 1.5
  rear_axle_m: 1.0
  desired_speed_kmh: {uniform: [90, 130]}
  depart_m: 100
  depart_lane: {choice: [0, 1, 2]}
  camera_mount: {x_m: 1.9311, y_m: 0.1072, z_m: 1.2488, yaw_deg: -1.278, pitch_deg: -0.491, roll_deg: 0.416}
  radar_mount: {x_m: 3.8126, y_m: -0.0024, z_m: 0.3656, yaw_deg: -0.70, pitch_deg: 0.85, roll_deg: 0.125}
  camera_delay_s: 0

environment:
  time_of_day_h: {uniform: [21.5, 23.5]}
  weather: clear
  noise_sigma: {uniform: [3, 6]}

sampling:
  seed: 71
  episodes: 4
  frames_per_episode: 100
  frame_interval_s: 0.2
  image_width_px: 640
  image_height_px: 352
  supersampling: 2
