# radcam model card (docs/models.md). Every figure below was measured with the command beside it
# on 2026-12-22 on the project's 2-core CPU machine.
name: ego-nuscenes
summary: "nuScenes' CAM_FRONT + ARS408 RADAR_FRONT rig on a car in a city street that keeps left, trained only on radcam's ego-nuscenes data (coarse + fine, 240x150)"
trained_on: "ego-nuscenes (scenarios/ego-nuscenes.yaml: traffic keeping left, parked cars, street lights, signs and buildings drawn and reflected, city speeds): train seed 161, 40 episodes x 100 frames; validation seed 162, 8 x 50; stored at 480x270, the network's input 240x150; the paper's decalibration ranges (tilt and pan +-10, roll +-5 deg, translation noise 0.1 m)"
command: "bash bench/ego/run.sh build/radcam out/bench/ego-left   (radcam train --data out/bench/ego-left/data/train --val out/bench/ego-left/data/val --out out/bench/ego-left/model --epochs 15 --threads 2; then radcam models pack --from out/bench/ego-left/model --out models/ego-nuscenes)"
figures:
  - "per frame with each frame's pan from the car's motion (eval --pan-from-motion --seed 2, 2026-12-25): real nuScenes scene-0061 0.72 / 1.33 / 2.14 / 2.87 deg (35 % of 8.09; 36 of 38 panned); the synthetic test drive at 960x540 2.71 -> 1.50"
  - "validation (ego-nuscenes seed 162, 400 samples): coarse 4.31 deg (best epoch 15 of 15, 2,161 s), fine 2.56 deg (best epoch 13 of 15, 747 s), 2 cores shared with a second training"
  - "ego-nuscenes test set (seed 163, 4 x 50 frames), random protocol --seed 2, tilt / pan / roll / total: initial 4.90 / 5.48 / 2.39 / 8.47, coarse 0.81 / 3.13 / 1.81 / 4.19, fine 0.39 / 2.23 / 0.96 / 2.73 deg (32 % of the initial error)"
  - "nuScenes scene-0061 (real, 38 keyframes, radcam import --from nuscenes), random --seed 2: initial 4.85 / 5.19 / 2.07 / 8.09, coarse 1.36 / 5.12 / 2.42 / 6.46, fine 0.77 / 5.71 / 2.12 / 6.56 deg (81 %): tilt corrected (slope of the signed error on the initial one 0.04), roll mostly (0.10), pan partly (0.82, bias -1.45 deg); 2 of 38 flagged by the trust check. The previous ego-nuscenes model (no roadside objects, traffic keeping right) left 8.06 deg (100 %), the a9-gantry model of bench/real 16.55 deg"
  - "bench/pretrain splits (static, 50 decalibrations), nuScenes frames 26-38: this model alone 6.07 deg (77 %), fine-tuned on frames 1-25 5.80 deg (74 %); aiMotive frames 31-50: alone 5.37 deg (68 %), fine-tuned 3.98 deg (51 %) (MODEL=out/bench/ego-left/model bash bench/pretrain/run.sh build/radcam out/bench/pretrain-ego-left)"
  - "calibrating the nuScenes drive from a 3 / -4 / 2 deg decalibration (5.35 deg): 3.34 deg left (tilt 0.32, pan 3.31, roll 0.35); the synthetic test drive 0.76 deg"
  - "half precision (these weights) against the trained fp32 model, same samples: fine total 6.53 vs 6.56 deg on nuScenes, 2.73 vs 2.73 on the test set, 2.32 vs 2.33 on the check below"
limits: "Calibrates tilt and roll of a car's front camera + 2D radar and part of its pan; on real data pan keeps most of its error per frame (slope 0.82): over a drive, take the pan from the car's motion (calibrate --pan-from-motion; the real scene-0061 drive 5.35 -> 0.93 deg). The radar input is 2D (z = 0), as nuScenes stores it. Trained within the paper's ranges: the trust check refuses corrections beyond them + 2 deg. Not for fixed stations (use a station model) and not refinable (--refine needs a fixed station)."
checks:
  - {scenario: ego-nuscenes, seed: 163, episodes: 1, frames: 40, protocol: random, eval_seed: 2,
     stage: fine, total_deg: 2.32, tolerance_deg: 0.15}
