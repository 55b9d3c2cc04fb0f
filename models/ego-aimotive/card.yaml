# radcam model card (docs/models.md). Every figure below was measured with the command beside it
# on 2026-12-21 on the project's 2-core CPU machine.
name: ego-aimotive
summary: "aiMotive's front camera (distorted) + Smartmicro 4D front radar rig on a car, trained only on radcam's ego-aimotive data (coarse + fine, 240x150)"
trained_on: "ego-aimotive (scenarios/ego-aimotive.yaml): train seed 161, 40 episodes x 100 frames; validation seed 162, 8 x 50; stored at 640x352, the network's input 240x150; the paper's decalibration ranges (tilt and pan +-10, roll +-5 deg, translation noise 0.1 m)"
command: "RIG=aimotive bash bench/ego/run.sh build/radcam out/bench/ego-aimotive   (radcam train --data out/bench/ego-aimotive/data/train --val out/bench/ego-aimotive/data/val --out out/bench/ego-aimotive/model --epochs 15 --threads 2; then radcam models pack --from out/bench/ego-aimotive/model --out models/ego-aimotive)"
figures:
  - "per frame with each frame's pan from the car's motion (eval --pan-from-motion --seed 2, 2026-12-25): real aiMotive night motorway 1.50 / 1.83 / 1.77 / 3.36 deg (39 % of 8.60; 44 of 50 panned)"
  - "validation (ego-aimotive seed 162, 400 samples): coarse 3.20 deg (best epoch 13 of 15, 409 s), fine 1.65 deg (best epoch 11 of 15, 452 s)"
  - "ego-aimotive test set (seed 163, 4 x 50 frames), random protocol --seed 2, tilt / pan / roll / total: initial 4.90 / 5.48 / 2.39 / 8.47, coarse 0.75 / 1.55 / 2.22 / 3.15, fine 0.35 / 0.81 / 1.36 / 1.81 deg (21 %)"
  - "aiMotive night motorway (real, 50 frames, radcam import --from aimotive), random --seed 2: initial 5.20 / 5.54 / 2.21 / 8.60, coarse 1.77 / 2.37 / 2.34 / 4.23, fine 1.50 / 2.71 / 1.78 / 3.80 deg (44 %); what is left is mostly a constant offset (bias +1.50 / -2.65 / +0.29 deg; slopes 0.01 / 0.10 / 0.60), 0 of 50 flagged"
  - "bench/pretrain splits (static, 50 decalibrations), aiMotive frames 31-50: this model alone 4.47 deg (57 %), fine-tuned on frames 1-30 3.35 deg (43 %); nuScenes frames 26-38: alone 9.99 deg (127 %; 8.99, 115 %, with nuScenes' flat detections given on their plane, since 2026-12-25), fine-tuned 6.57 deg (84 %)"
  - "bench/pretrain with 20 decalibrated samples of each real frame per epoch (since 2026-12-25; MODEL=ego-aimotive bash bench/pretrain/run.sh build/radcam out/bench/pretrain-ego-aimotive-spf), aiMotive frames 31-50, static: fine-tuned on frames 1-22 (early stopping on 23-30) 0.40 / 1.50 / 1.78 / 2.64 deg (34 %; 2 of 1,000 flagged), from scratch on the same frames 3.29 (42 %); its drive (calibrate --data the frames 31-50 --decalibrate 3,-4,2 --pan-from-motion) 1.06 deg with the fine-tuned model, 1.46 with this one"
  - "calibrating the aiMotive drive from a 3 / -4 / 2 deg decalibration (5.35 deg): 3.31 deg left (tilt 1.33, pan 2.91, roll 0.89); the synthetic test drive: 0.43 deg"
  - "half precision (these weights) against the trained fp32 model, same samples: fine total 3.80 vs 3.80 deg on aiMotive, 1.81 vs 1.81 on the test set, 1.59 vs 1.59 on the check below"
limits: "A car's front camera with strong barrel distortion and a radar that measures elevation, on a motorway by day or dusk (radcam renders no night yet, the recording is at night). On the real recording it leaves a constant offset of 1.5 deg tilt and 2.7 deg pan. The pan is not the recording's calibration's (the car's motion agrees with the file within 0.4 deg, bench/real/ego_motion.py): over a drive, calibrate --pan-from-motion removes it (5.35 -> 1.66 deg, tilt and roll left). Trained within the paper's ranges: the trust check refuses corrections beyond them + 2 deg. Not refinable (--refine needs a fixed station)."
checks:
  - {scenario: ego-aimotive, seed: 163, episodes: 1, frames: 40, protocol: random, eval_seed: 2,
     stage: fine, total_deg: 1.59, tolerance_deg: 0.15}
