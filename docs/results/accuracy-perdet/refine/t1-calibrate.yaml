# radcam calibrate: the corrected radar-to-camera extrinsic
T_camera_radar:
  - [0.04981083984840687, -0.9984918335732583, 0.023085461249653605, -0.7015701268480785]
  - [-0.09258020898823056, -0.027630632022805395, -0.9953217836849129, 0.3553199105947894]
  - [0.9944585386718203, 0.04744055713767721, -0.09381688761185199, 0.2674829307624565]
  - [0, 0, 0, 1]
initial_T_camera_radar:
  - [-0.03954136965545615, -0.9986055322887439, 0.03497814986652779, -0.7240530667572374]
  - [-0.12337677972011366, -0.029858347461176438, -0.9919106055047414, 0.3463031062746443]
  - [0.9915718079451763, -0.043536995408530024, -0.12202409483021176, 0.2140591392675475]
  - [0, 0, 0, 1]
correction_tilt_pan_roll_deg: [-1.7794129704357287, 5.164850108266605, -0.04408751931485594]
frames_used: 2600
spread_mean_deg: 0.8094224648095663
spread_max_deg: 3.683109107794911
model: "out/bench/accuracy-perdet/model"
restart_pairs: 0
# the averaged correction's standard error, from the spread of the per-frame estimates
standard_error_deg: {tilt: 0.006373897031, pan: 0.01747106202, roll: 0.002257728191}
# per-frame estimates outside the model's trained decalibration range (+ 2 deg), left out of the average
frames_outside_trained_range: 0
trusted: true
# absolute rotation errors against the dataset's true extrinsic, degrees
error_initial_deg: {tilt: 3, pan: 4, roll: 2, total: 5.345552148}
error_corrected_deg: {tilt: 1.389217283, pan: 1.223085234, roll: 1.675480427, total: 2.50648489}
