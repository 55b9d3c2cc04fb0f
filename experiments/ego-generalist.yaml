# One cascade for car rigs radcam was not built for (docs/experiments/ego-rigs.md, "The
# generalist"): trained on the ego-perspectives family (every street its own road, traffic,
# roadside, light, camera lens and mounting, radar mounting, range, field of view and 2D flavour,
# and timing between the two), then measured on both real recordings (nuScenes scene-0061,
# the aiMotive night motorway) and on synthetic drives of both built-in rigs, beside the
# rig-specific shipped models (ego-nuscenes, ego-aimotive) on the same sets; each real drive
# calibrated from a known decalibration of the camera mount (3 / -4 / 2 deg), also with the pan
# from the car's motion. Its first run (80 streets) stayed behind the rig models; the run with
# --set episodes=320 --set frames=25 --set epochs=60 is shipped as models/ego
# (docs/experiments/ego-rigs.md). One to two hours alone on 2 cores; every step resumes.
#
#   radcam study run ego-generalist [--set recorded=PATH] [--set threads=N]
#
# `recorded` is the folder holding the recordings (the project's test data: never copied into
# the repository; each has its licence in a NOTICE).
name: ego-generalist
description: a cascade trained on the ego-perspectives family, on both real recordings and both built-in rigs
variables:
  - recorded=../shared/recorded
  - episodes=80              # training streets, FRAMES each
  - frames=100
  - epochs=15                # per stage, at most (early stopping)
  - threads=2
steps:
  - title: generate train (ego-perspectives, ${episodes} x ${frames} frames, seed 171)
    run: [generate, --scenario, ego-perspectives, --out, "${out}/data/train", --seed, "171", --set, "sampling.episodes=${episodes}", --set, "sampling.frames_per_episode=${frames}"]
    creates: ${out}/data/train/dataset.yaml
  - title: generate val (ego-perspectives, 16 x 50 frames, seed 172)
    run: [generate, --scenario, ego-perspectives, --out, "${out}/data/val", --seed, "172", --set, sampling.episodes=16, --set, sampling.frames_per_episode=50]
    creates: ${out}/data/val/dataset.yaml
  - title: generate a synthetic ego-nuscenes test drive (4 x 50 frames, seed 163)
    run: [generate, --scenario, ego-nuscenes, --out, "${out}/data/test-nuscenes", --seed, "163", --set, sampling.episodes=4, --set, sampling.frames_per_episode=50]
    creates: ${out}/data/test-nuscenes/dataset.yaml
  - title: generate a synthetic ego-aimotive test drive (4 x 50 frames, seed 163)
    run: [generate, --scenario, ego-aimotive, --out, "${out}/data/test-aimotive", --seed, "163", --set, sampling.episodes=4, --set, sampling.frames_per_episode=50]
    creates: ${out}/data/test-aimotive/dataset.yaml
  - title: import nuScenes scene-0061
    run: [import, --from, nuscenes, "${recorded}/nuscenes-scene-0061", --out, "${out}/data/nuscenes"]
    creates: ${out}/data/nuscenes/frames.csv
  - title: import the aiMotive night motorway
    run: [import, --from, aimotive, "${recorded}/aimotive-motorway-night", --out, "${out}/data/aimotive"]
    creates: ${out}/data/aimotive/frames.csv
  - title: train (at most ${epochs} epochs per stage)
    run: [train, --data, "${out}/data/train", --val, "${out}/data/val", --out, "${out}/model", --epochs, "${epochs}", --threads, "${threads}"]
    creates: ${out}/model/fine.pt
  - {title: nuScenes by the generalist (random), run: [eval, --data, "${out}/data/nuscenes", --model, "${out}/model", --protocol, random, --seed, "2", --out, "${out}/reports/nuscenes-generalist", --threads, "${threads}"], creates: "${out}/reports/nuscenes-generalist/report.json"}
  - {title: nuScenes by models/ego-nuscenes (random), run: [eval, --data, "${out}/data/nuscenes", --model, ego-nuscenes, --protocol, random, --seed, "2", --out, "${out}/reports/nuscenes-ego-nuscenes", --threads, "${threads}"], creates: "${out}/reports/nuscenes-ego-nuscenes/report.json"}
  - {title: aiMotive by the generalist (random), run: [eval, --data, "${out}/data/aimotive", --model, "${out}/model", --protocol, random, --seed, "2", --out, "${out}/reports/aimotive-generalist", --threads, "${threads}"], creates: "${out}/reports/aimotive-generalist/report.json"}
  - {title: aiMotive by models/ego-aimotive (random), run: [eval, --data, "${out}/data/aimotive", --model, ego-aimotive, --protocol, random, --seed, "2", --out, "${out}/reports/aimotive-ego-aimotive", --threads, "${threads}"], creates: "${out}/reports/aimotive-ego-aimotive/report.json"}
  - {title: the synthetic ego-nuscenes drive by the generalist, run: [eval, --data, "${out}/data/test-nuscenes", --model, "${out}/model", --protocol, random, --seed, "2", --out, "${out}/reports/test-nuscenes-generalist", --threads, "${threads}"], creates: "${out}/reports/test-nuscenes-generalist/report.json"}
  - {title: the synthetic ego-nuscenes drive by models/ego-nuscenes, run: [eval, --data, "${out}/data/test-nuscenes", --model, ego-nuscenes, --protocol, random, --seed, "2", --out, "${out}/reports/test-nuscenes-ego-nuscenes", --threads, "${threads}"], creates: "${out}/reports/test-nuscenes-ego-nuscenes/report.json"}
  - {title: the synthetic ego-aimotive drive by the generalist, run: [eval, --data, "${out}/data/test-aimotive", --model, "${out}/model", --protocol, random, --seed, "2", --out, "${out}/reports/test-aimotive-generalist", --threads, "${threads}"], creates: "${out}/reports/test-aimotive-generalist/report.json"}
  - {title: the synthetic ego-aimotive drive by models/ego-aimotive, run: [eval, --data, "${out}/data/test-aimotive", --model, ego-aimotive, --protocol, random, --seed, "2", --out, "${out}/reports/test-aimotive-ego-aimotive", --threads, "${threads}"], creates: "${out}/reports/test-aimotive-ego-aimotive/report.json"}
  - {title: the validation streets by the generalist, run: [eval, --data, "${out}/data/val", --model, "${out}/model", --protocol, random, --seed, "2", --out, "${out}/reports/val-generalist", --threads, "${threads}"], creates: "${out}/reports/val-generalist/report.json"}
  - title: calibrate the nuScenes drive (the generalist) from a 3 / -4 / 2 deg decalibration
    run: [calibrate, --data, "${out}/data/nuscenes", --model, "${out}/model", --decalibrate, "3,-4,2", --out, "${out}/reports/calibrate-nuscenes.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-nuscenes.yaml
  - title: calibrate the aiMotive drive (the generalist) from the same decalibration
    run: [calibrate, --data, "${out}/data/aimotive", --model, "${out}/model", --decalibrate, "3,-4,2", --out, "${out}/reports/calibrate-aimotive.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-aimotive.yaml
  - title: calibrate the nuScenes drive (the generalist), the pan from the car's motion
    run: [calibrate, --data, "${out}/data/nuscenes", --model, "${out}/model", --decalibrate, "3,-4,2", --pan-from-motion, --out, "${out}/reports/calibrate-nuscenes-motion.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-nuscenes-motion.yaml
  - title: calibrate the aiMotive drive (the generalist), the pan from the car's motion
    run: [calibrate, --data, "${out}/data/aimotive", --model, "${out}/model", --decalibrate, "3,-4,2", --pan-from-motion, --out, "${out}/reports/calibrate-aimotive-motion.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-aimotive-motion.yaml
  - title: the table of the reports
    run: [compare, --title, "experiments/ego-generalist, trained on ego-perspectives", --out, "${out}/table.md",
          --report, "real nuScenes, the generalist, random=${out}/reports/nuscenes-generalist",
          --report, "real nuScenes, models/ego-nuscenes, random=${out}/reports/nuscenes-ego-nuscenes",
          --report, "real aiMotive, the generalist, random=${out}/reports/aimotive-generalist",
          --report, "real aiMotive, models/ego-aimotive, random=${out}/reports/aimotive-ego-aimotive",
          --report, "synthetic ego-nuscenes, the generalist, random=${out}/reports/test-nuscenes-generalist",
          --report, "synthetic ego-nuscenes, models/ego-nuscenes, random=${out}/reports/test-nuscenes-ego-nuscenes",
          --report, "synthetic ego-aimotive, the generalist, random=${out}/reports/test-aimotive-generalist",
          --report, "synthetic ego-aimotive, models/ego-aimotive, random=${out}/reports/test-aimotive-ego-aimotive",
          --report, "ego-perspectives validation streets, the generalist, random=${out}/reports/val-generalist"]
index:
  - include: ${out}/table.md
  - markdown: |
      ## Calibrating the real drives

      From a 3 / -4 / 2 deg decalibration of the camera mount (`radcam calibrate --decalibrate`),
      the corrections averaged over each drive, by the generalist. nuScenes scene-0061:
  - excerpt: ${out}/reports/calibrate-nuscenes.yaml
    prefixes: [frames_used, trusted, error_]
  - markdown: "The aiMotive night motorway:"
  - excerpt: ${out}/reports/calibrate-aimotive.yaml
    prefixes: [frames_used, trusted, error_]
  - markdown: "The same drives with the pan from the car's motion (`--pan-from-motion`), nuScenes:"
  - excerpt: ${out}/reports/calibrate-nuscenes-motion.yaml
    prefixes: [pan_from_motion, error_]
  - markdown: "aiMotive:"
  - excerpt: ${out}/reports/calibrate-aimotive-motion.yaml
    prefixes: [pan_from_motion, error_]
  - say: |
      The generalist: nuScenes $[${out}/reports/nuscenes-generalist/report.json:stages.initial.total] -> $[${out}/reports/nuscenes-generalist/report.json:stages.fine.total] deg (models/ego-nuscenes $[${out}/reports/nuscenes-ego-nuscenes/report.json:stages.fine.total]), aiMotive $[${out}/reports/aimotive-generalist/report.json:stages.initial.total] -> $[${out}/reports/aimotive-generalist/report.json:stages.fine.total] deg (models/ego-aimotive $[${out}/reports/aimotive-ego-aimotive/report.json:stages.fine.total]), random protocol.
  - markdown: "## What ran"
  - timings: true
