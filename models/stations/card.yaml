# radcam model card (docs/models.md). Every figure below was measured with the command beside it
# on 2026-12-22 on the project's 2-core CPU machine.
name: stations
summary: "The fixed-station generalist (coarse + fine + fine2, 240x150): 48 randomised perspectives stations at the paper site's lenses and pitches, cameras turned per training frame, the radar input averaged over the detections"
trained_on: "perspectives (scenarios/perspectives.yaml) with station.camera.focal_length_mm drawn from {16, 25, 35} and station.camera.pose.pitch_deg from U(3, 10): train seed 211, 48 stations x 800 frames (31,155 samples after the >= 10 detections filter); validation seed 212, 20 stations x 65 frames (1,010 samples); stored at 240x150; each training frame's camera turned by U(+-3 / +-3 / +-2 deg) of tilt / pan / roll (camera_turn_deg), the radar input averaged over the detections (radar_per_detection); the paper's decalibration ranges (tilt and pan +-10, roll +-5 deg, translation noise 0.1 m); at most 60 epochs per stage with early stopping, the RGB stream frozen after 3"
command: "TRAIN=perspectives EPISODES=48 FRAMES=38400 FREEZE=3 EPOCHS=60 DECALS=30 THREADS=2 FINE_STAGES=2 REFINE=1 TRAIN_SET='station.camera.focal_length_mm={choice: [16, 25, 35]};station.camera.pose.pitch_deg={uniform: [3, 10]}' TRAIN_OPTIONS='radar_per_detection=true;camera_turn_deg=[3, 3, 2]' bash bench/accuracy/run.sh build/radcam out/bench/accuracy-stations3   (or radcam study run accuracy --profile stations); then radcam models pack --from out/bench/accuracy-stations3/model --out models/stations"
figures:
  - "validation (20 perspectives stations, seed 212, 1,010 samples): coarse 3.41 deg (best epoch 47 of 57, early stop), fine 3.20 deg (best epoch 23 of 33), fine2 3.20 deg (best epoch 18 of 28); tilt / pan / roll after fine2 0.85 / 1.19 / 2.50: roll is not learnt (2.50 is the mean of |U(+-5)|, the no-learning level)"
  - "T1 (a9-gantry seed 203, a later time window, 2,596 samples), random protocol, tilt / pan / roll / total: initial 4.28 / 4.94 / 2.50 / 7.73, coarse 1.25 / 1.11 / 2.49 / 3.28, fine (after fine2) 0.70 / 0.84 / 2.48 / 2.88 deg; 0 flagged"
  - "T1 refined per frame (eval --refine, its trust check keeping 0.9): 0.11 / 0.23 / 0.68 / 0.79 deg; static protocol (30 decalibrations, 61,405 samples) fine 3.76 deg, averaged over 50 frames (temporal) 3.53"
  - "T2 (the unseen a9-gantry-b, 2,564 samples): initial 7.36, coarse 3.39, fine 1.17 / 1.15 / 2.46 / 3.24 deg; refined per frame 0.23 / 0.51 / 0.98 / 1.25 deg; static 4.24, temporal over 50 frames 3.96 (the a9-gantry model: fine 6.30, refined 5.97)"
  - "T3 (a station of another kind: an 800 m curve, three lanes, a 7 m gantry, a 16 mm lens, 2,583 samples): initial 7.72, fine 0.85 / 1.77 / 2.50 / 3.47 deg; refined per frame 0.25 / 0.44 / 1.14 / 1.35 deg; static 4.03, temporal 3.86 (the a9-gantry model: fine 5.78, refined 4.52)"
  - "the 20 validation stations (993 samples): fine 0.85 / 1.16 / 2.56 / 3.25 deg, refined per frame 0.48 / 0.67 / 1.95 / 2.32 deg (their haze, noise and exposure vary: the refinement's fixed grey-level threshold does less there)"
  - "calibrate --refine over 40 frames of the unseen a9-gantry-b (seed 163) from tilt 3, pan -4, roll 2 deg (5.35): 0.045 deg (2.9 s)"
  - "half precision (these weights) against the trained fp32 model, same samples: fine total 2.86 vs 2.86 deg on the first check below, 2.65 vs 2.65 on the second"
limits: "Any fixed station of the paper's kind (a gantry or pole above a motorway, lenses 16-35 mm, pitched 3-10 deg down): tilt and pan to about a degree per frame; roll is not learnt per frame (it stays at its initial error): calibrate --refine over the station's frames corrects it. Trained within the paper's ranges: the trust check refuses corrections beyond them + 2 deg. Not for cars (use an ego model)."
checks:
  - {scenario: a9-gantry-b, seed: 163, episodes: 1, frames: 40, protocol: random, eval_seed: 2,
     stage: fine, total_deg: 2.86, tolerance_deg: 0.15}
  - {scenario: perspectives, seed: 163, episodes: 1, frames: 40, protocol: random, eval_seed: 2,
     stage: fine, total_deg: 2.65, tolerance_deg: 0.15}
