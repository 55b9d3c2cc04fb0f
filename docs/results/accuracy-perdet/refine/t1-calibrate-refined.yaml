# radcam calibrate: the corrected radar-to-camera extrinsic
T_camera_radar:
  - [0.024477167268345833, -0.9996989543775563, -0.001693782435326612, -0.6976527828266665]
  - [-0.07022707427210917, -2.9368146411743942e-05, -0.9975310306836036, 0.38003621374753654]
  - [0.9972306785903137, 0.02453568327829445, -0.07020665156785459, 0.2425965186366776]
  - [0, 0, 0, 1]
initial_T_camera_radar:
  - [-0.03954136965545615, -0.9986055322887439, 0.03497814986652779, -0.7240530667572374]
  - [-0.12337677972011366, -0.029858347461176438, -0.9919106055047414, 0.3463031062746443]
  - [0.9915718079451763, -0.043536995408530024, -0.12202409483021176, 0.2140591392675475]
  - [0, 0, 0, 1]
correction_tilt_pan_roll_deg: [-3.1028787151518302, 3.812208396100077, -1.6360960893755443]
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
# after the cascade, refined against the lower edges of the moving vehicles (radcam calibrate --refine): what it turned (included in the correction above), over how many frames, and the RMS distance of the detections to the edges before and after, pixels
refinement_tilt_pan_roll_deg: [-1.325, -1.35, -1.55]
refine_frames: 400
refine_rms_px: [3.351001117, 1.861720841]
# absolute rotation errors against the dataset's true extrinsic, degrees
error_initial_deg: {tilt: 3, pan: 4, roll: 2, total: 5.345552148}
error_corrected_deg: {tilt: 0.02495192636, pan: 0.08722875674, roll: 0.1572635989, total: 0.1815414961}
