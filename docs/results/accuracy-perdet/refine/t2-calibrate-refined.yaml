# radcam calibrate: the corrected radar-to-camera extrinsic
T_camera_radar:
  - [-0.044867346250981814, -0.9988900338199671, 0.014339510993741023, 0.9021248337326196]
  - [-0.07950359860753825, -0.010738094468758294, -0.9967767408681002, 0.5387632594035658]
  - [0.9958243314203796, -0.045862769893728984, -0.07893356249928739, -0.21425436910301263]
  - [0, 0, 0, 1]
initial_T_camera_radar:
  - [-0.11096516235133184, -0.9922811033195121, 0.055361943059780185, 0.8949995615902109]
  - [-0.1344802476965417, -0.04020157388276481, -0.990100447650048, 0.5781182395980646]
  - [0.9846836018355436, -0.11731174473325498, -0.1289812343863256, -0.12147051410673877]
  - [0, 0, 0, 1]
correction_tilt_pan_roll_deg: [-3.0910475736765353, 3.9832032772293595, -1.8360584816429266]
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
# after the cascade, refined against the lower edges of the moving vehicles (radcam calibrate --refine): what it turned (included in the correction above), over how many frames, and the RMS distance of the detections to the edges before and after, pixels
refinement_tilt_pan_roll_deg: [0.1, 0.85, -1.9]
refine_frames: 400
refine_rms_px: [2.8319205, 2.01783543]
# absolute rotation errors against the dataset's true extrinsic, degrees
error_initial_deg: {tilt: 3, pan: 4, roll: 2, total: 5.345552148}
error_corrected_deg: {tilt: 0.04210685591, pan: 0.08306393317, roll: 0.05203660549, total: 0.1066641233}
