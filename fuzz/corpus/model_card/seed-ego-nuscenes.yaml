# radcam model card (docs/models.md). Every figure below was measured with the command beside it
# on 2026-12-21 on the project's 2-core CPU machine.
name: ego-nuscenes
summary: "nuScenes' CAM_FRONT + ARS408 RADAR_FRONT rig on a car, trained only on radcam's ego-nuscenes data (coarse + fine, 240x150)"
trained_on: "ego-nuscenes (scenarios/ego-nuscenes.yaml): train seed 161, 40 episodes x 100 frames; validation seed 162, 8 x 50; stored at 480x270, the network's input 240x150; the paper's decalibration ranges (tilt and pan +-10, roll +-5 deg, translation noise 0.1 m)"
command: "bash bench/ego/run.sh build/radcam out/bench/ego   (radcam train --data out/bench/ego/data/train --val out/bench/ego/data/val --out out/bench/ego/model --epochs 15 --threads 2; then radcam models pack --from out/bench/ego/model --out models/ego-nuscenes)"
figures:
  - "validation (ego-nuscenes seed 162, 400 samples): coarse 4.23 deg (best epoch 13 of 15, 1,732 s), fine 2.22 deg (best epoch 13 of 15, 541 s)"
  - "ego-nuscenes test set (seed 163, 4 x 50 frames), random protocol --seed 2, tilt / pan / roll / total: initial 4.90 / 5.48 / 2.39 / 8.47, coarse 0.89 / 3.04 / 2.10 / 4.20, fine 0.31 / 1.78 / 0.96 / 2.24 deg (26 % of the initial error)"
  - "nuScenes scene-0061 (real, 38 keyframes, radcam import --from nuscenes), random --seed 2: initial 4.85 / 5.19 / 2.07 / 8.09, coarse 1.21 / 6.76 / 1.82 / 7.41, fine 0.82 / 7.40 / 2.16 / 8.06 deg (100 %): tilt is corrected (17 % of it left, slope 0.08), roll mostly (slope 0.31), pan not at all (slope 1.14, bias -2.44 deg); 0 of 38 flagged by the trust check. The a9-gantry model of bench/real took the same scene from 8.29 to 16.55 deg"
  - "half precision (these weights) against the trained fp32 model, same samples: fine total 8.10 vs 8.06 deg on nuScenes, 2.24 vs 2.24 on the test set, 2.63 vs 2.65 on the check below"
limits: "Calibrates tilt and roll of a car's front camera + 2D radar; its pan on real data is no better than the decalibration (radcam's roadside world lacks the near, wide static reflectors of a city street: docs/experiments/ego-rigs.md 'Ego rigs'). The radar input is 2D (z = 0), as nuScenes stores it. Trained within the paper's ranges: the trust check refuses corrections beyond them + 2 deg. Not for fixed stations (use a station model) and not refinable (--refine needs a fixed station)."
checks:
  - {scenario: ego-nuscenes, seed: 163, episodes: 1, frames: 40, protocol: random, eval_seed: 2,
     stage: fine, total_deg: 2.63, tolerance_deg: 0.15}
