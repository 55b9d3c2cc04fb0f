format_version: 1
source: recorded
name: "pjlab"
rigs:
  - id: 3
    camera: {width_px: 48, height_px: 30, fx_px: 40, fy_px: 40, cx_px: 24, cy_px: 15}
    T_camera_radar:
      - [0, -1, 0, 0.3]
      - [0, 0, -1, 0.5]
      - [1, 0, 0, -0.2]
      - [0, 0, 0, 1]
