# The default station, modelled on the paper's (Providentia, A9 near Munich): an 8-lane
# Autobahn (RQ 43.5), sensors on a gantry about 9 m above the road looking along the traffic,
# a 25 mm lens on a 1920x1200 Basler acA1920-50gc, a traffic radar beside the camera.
# Sources and assumptions: docs/sensors.md; every key: docs/scenario.md.
name: a9-gantry
description: A9-like 8-lane Autobahn, straight, camera and radar on a gantry looking north-bound traffic.

road:
  alignment: straight
  length_m: 1400
  lanes_per_direction: 4
  lane_width_m: 3.75
  inner_edge_strip_m: 0.75
  median_width_m: 2.5
  median_barrier: true
  hard_shoulder_width_m: 2.5
  verge_width_m: 1.5
  outer_barriers: true

traffic:
  # Daytime peak and shoulder hours on a section carrying 134,000-153,000 vehicles/day: 6-7 % of
  # the daily volume per hour, split over the two carriageways (docs/scenario.md).
  flow_forward_veh_h: 5000
  flow_backward_veh_h: 5000
  speed_limit_kmh: 130
  step_length_s: 0.1
  warmup_s: 90

station:
  station_m: 450             # 950 m of road ahead of the gantry
  view: forward              # looking along the forward carriageway's traffic
  gantry_height_m: 8.0
  camera:
    width_px: 1920
    height_px: 1200
    focal_length_mm: 25
    pixel_size_um: 5.86
    pose: {along_m: 0, lateral_m: -4.0, height_m: 1.0, yaw_deg: 0.5, pitch_deg: 5.5, roll_deg: 0.3}
  radar:
    pose: {along_m: 0.2, lateral_m: -3.3, height_m: 0.6, yaw_deg: -1.0, pitch_deg: 1.5, roll_deg: 0}
    # A long-range traffic-management radar that covers every lane the camera sees out to where
    # cars are ~10 px wide at 240x150 (docs/radar-model.md, "The built-in stations").
    model: {max_range_m: 300}

environment:
  time_of_day_h: 13
  weather: clear

sampling:
  seed: 1
  episodes: 1
  frames_per_episode: 200
  frame_interval_s: 1.0
  image_width_px: 480
  image_height_px: 300
  supersampling: 3           # rendered 3x per side and box-filtered, like a camera frame scaled down
