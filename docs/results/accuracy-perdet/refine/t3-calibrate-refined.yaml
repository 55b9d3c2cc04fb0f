# radcam calibrate: the corrected radar-to-camera extrinsic
T_camera_radar:
  - [0.025540480791349476, -0.9996730587518222, 0.0012080756275097762, -0.6985699462273461]
  - [-0.13926266858368397, -0.004754679729325881, -0.9902440619158603, 0.36015448635518105]
  - [0.9899260542989551, 0.025123069606371992, -0.1393385746792886, 0.2688657214785793]
  - [0, 0, 0, 1]
initial_T_camera_radar:
  - [-0.036990096592347366, -0.9985356654577849, 0.039474771219946234, -0.7252742972916576]
  - [-0.19224448946218836, -0.031653502954965954, -0.980836434897329, 0.327019922997123]
  - [0.9806496770129031, -0.04387004170796108, -0.19079211308392813, 0.23882035853562922]
  - [0, 0, 0, 1]
correction_tilt_pan_roll_deg: [-3.1204215486587774, 3.859146072454273, -1.4661383267377626]
frames_used: 2587
spread_mean_deg: 1.0073056094600092
spread_max_deg: 5.119325597687804
model: "out/bench/accuracy-perdet/model"
restart_pairs: 0
# the averaged correction's standard error, from the spread of the per-frame estimates
standard_error_deg: {tilt: 0.01153095283, pan: 0.01978861706, roll: 0.004865004426}
# per-frame estimates outside the model's trained decalibration range (+ 2 deg), left out of the average
frames_outside_trained_range: 0
trusted: true
# after the cascade, refined against the lower edges of the moving vehicles (radcam calibrate --refine): what it turned (included in the correction above), over how many frames, and the RMS distance of the detections to the edges before and after, pixels
refinement_tilt_pan_roll_deg: [0.8, -1.825, -1.65]
refine_frames: 400
refine_rms_px: [3.289387474, 1.631866961]
# absolute rotation errors against the dataset's true extrinsic, degrees
error_initial_deg: {tilt: 3, pan: 4, roll: 2, total: 5.345552148}
error_corrected_deg: {tilt: 0.008883371122, pan: 0.03983459481, roll: 0.3246595036, total: 0.3272116943}
