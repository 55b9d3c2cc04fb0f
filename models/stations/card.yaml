# radcam model card (docs/models.md). Every figure below was measured with the command beside it
# on 2026-12-22 on the project's 2-core CPU machine.
name: stations
summary: "The fixed-station generalist (coarse + fine + fine2, 240x150): 48 randomised perspectives stations at the paper site's lenses and pitches, cameras turned per training frame, the radar input averaged over the detections"
trained_on: "perspectives (scenarios/perspectives.yaml) with station.camera.focal_length_mm drawn from {16, 25, 35} and station.camera.pose.pitch_deg from U(3, 10): train seed 211, 48 stations x 800 frames (31,155 samples after the >= 10 detections filter); validation seed 212, 20 stations x 65 frames (1,010 samples); stored at 240x150; each training frame's camera turned by U(+-3 / +-3 / +-2 deg) of tilt / pan / roll (camera_turn_deg), the radar input averaged over the detections (radar_per_detection); the paper's decalibration ranges (tilt and pan +-10, roll +-5 deg, translation noise 0.1 m); at most 60 epochs per stage with early stopping, the RGB stream frozen after 3"
command: "TRAIN=perspectives EPISODES=48 FRAMES=38400 FREEZE=3 EPOCHS=60 DECALS=30 THREADS=2 FINE_STAGES=2 REFINE=1 TRAIN_SET='station.camera.focal_length_mm={choice: [16, 25, 35]};station.camera.pose.pitch_deg={uniform: [3, 10]}' TRAIN_OPTIONS='radar_per_detection=true;camera_turn_deg=[3, 3, 2]' bash bench/accuracy/run.sh build/radcam out/bench/accuracy-stations3   (or radcam study run accuracy --profile stations); then radcam models pack --from out/bench/accuracy-stations3/model --out models/stations"
figures:
  - "validation (20 perspectives stations, seed 212, 1,010 samples): coarse 3.41 deg (best epoch 47 of 57, early stop), fine 3.20 deg (best epoch 23 of 33), fine2 3.20 deg (best epoch 18 of 28); tilt / pan / roll after fine2 0.85 / 1.19 / 2.50: roll is not learnt (2.50 is the mean of |U(+-5)|, the no-learning level)"
  - "T1 (a9-gantry seed 203, a later time window, 2,596 samples), random protocol, tilt / pan / roll / total: initial 4.28 / 4.94 / 2.50 / 7.73, coarse 1.25 / 1.11 / 2.49 / 3.28, fine (after fine2) 0.70 / 0.84 / 2.48 / 2.88 deg; 0 flagged"
  - "half precision (these weights) against the trained fp32 model, same samples: fine total 2.86 vs 2.86 deg on the first check below, 2.65 vs 2.65 on the second"
limits: "Any fixed station of the paper's kind (a gantry or pole above a motorway, lenses 16-35 mm, pitched 3-10 deg down): tilt and pan to about a degree per frame; roll is not learnt per frame (it stays at its initial error): calibrate --refine over the station's frames corrects it. Trained within the paper's ranges: the trust check refuses corrections beyond them + 2 deg. Not for cars (use an ego model)."
checks:
  - {scenario: a9-gantry-b, seed: 163, episodes: 1, frames: 40, protocol: random, eval_seed: 2,
     stage: fine, total_deg: 2.86, tolerance_deg: 0.15}
  - {scenario: perspectives, seed: 163, episodes: 1, frames: 40, protocol: random, eval_seed: 2,
     stage: fine, total_deg: 2.65, tolerance_deg: 0.15}
