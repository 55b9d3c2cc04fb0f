# radcam calibrate: the corrected radar-to-camera extrinsic
T_camera_radar:
  - [-0.05697696124255694, -0.9971957907548904, 0.048519900950981035, 0.8868619396492551]
  - [-0.0792093099221207, -0.04393054690244212, -0.9958895482283735, 0.5680023558278815]
  - [0.9952283713345523, -0.06058598806309243, -0.07648416137471355, -0.20211190903934434]
  - [0, 0, 0, 1]
initial_T_camera_radar:
  - [-0.11096516235133184, -0.9922811033195121, 0.055361943059780185, 0.8949995615902109]
  - [-0.1344802476965417, -0.04020157388276481, -0.990100447650048, 0.5781182395980646]
  - [0.9846836018355436, -0.11731174473325498, -0.1289812343863256, -0.12147051410673877]
  - [0, 0, 0, 1]
correction_tilt_pan_roll_deg: [-3.1916446492990684, 3.1319949942406233, 0.01655318978391685]
frames_used: 1424
spread_mean_deg: 1.5310347154511454
spread_max_deg: 10.386846397538926
model: "out/bench/accuracy-perdet/model"
restart_pairs: 0
# the averaged correction's standard error, from the spread of the per-frame estimates
standard_error_deg: {tilt: 0.01377511586, pan: 0.04920949101, roll: 0.003974788831}
# per-frame estimates outside the model's trained decalibration range (+ 2 deg), left out of the average
frames_outside_trained_range: 0
trusted: true
# absolute rotation errors against the dataset's true extrinsic, degrees
error_initial_deg: {tilt: 3, pan: 4, roll: 2, total: 5.345552148}
error_corrected_deg: {tilt: 0.08524411551, pan: 0.7632701574, roll: 1.846903013, total: 2.000736056}
