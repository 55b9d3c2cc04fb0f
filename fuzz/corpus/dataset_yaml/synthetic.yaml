# radcam dataset, see docs/dataset-format.md
format_version: 1
source: synthetic
name: "fuzz"
description: ""
generator: "radcam fuzz fixture"
fingerprint: "fuzz"
seed: 7
shard_index: 0
shard_count: 1
rigs:
  - id: 3
    camera:
      width_px: 48
      height_px: 30
      fx_px: 40
      fy_px: 40
      cx_px: 24
      cy_px: 15
      distortion: [-0.1, 0.01, 0.001, -0.001]
    T_camera_radar:
      - [1, 0, 0, 0.5]
      - [0, 1, 0, 0]
      - [0, 0, 1, 0]
      - [0, 0, 0, 1]
    episode: 0
    T_world_camera:
      - [1, 0, 0, 0]
      - [0, 1, 0, 0]
      - [0, 0, 1, 0]
      - [0, 0, 0, 1]
    T_world_radar:
      - [1, 0, 0, 0]
      - [0, 1, 0, 0]
      - [0, 0, 1, 0]
      - [0, 0, 0, 1]
    drawn:
      - path: "station.gantry_height_m"
        value: "8.5"
    scenario_yaml: ""
