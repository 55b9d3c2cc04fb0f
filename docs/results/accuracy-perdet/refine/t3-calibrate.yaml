# radcam calibrate: the corrected radar-to-camera extrinsic
T_camera_radar:
  - [0.06110937685465899, -0.9977999360902525, 0.025708589979278895, -0.6998805469804373]
  - [-0.12463449091885169, -0.033183204820550906, -0.9916476786597324, 0.34361138561313803]
  - [0.9903190837976585, 0.05739479467795644, -0.12638809204209583, 0.28652824578987246]
  - [0, 0, 0, 1]
initial_T_camera_radar:
  - [-0.036990096592347366, -0.9985356654577849, 0.039474771219946234, -0.7252742972916576]
  - [-0.19224448946218836, -0.031653502954965954, -0.980836434897329, 0.327019922997123]
  - [0.9806496770129031, -0.04387004170796108, -0.19079211308392813, 0.23882035853562922]
  - [0, 0, 0, 1]
correction_tilt_pan_roll_deg: [-3.9125653187826224, 5.690974602056535, 0.30897286857552697]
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
# absolute rotation errors against the dataset's true extrinsic, degrees
error_initial_deg: {tilt: 3, pan: 4, roll: 2, total: 5.345552148}
error_corrected_deg: {tilt: 0.7273606613, pan: 1.811795832, roll: 1.999012398, total: 2.785910858}
