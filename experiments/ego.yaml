# What radcam's ego-rig data is worth on the real recording of the same rig (docs/experiments/ego-rigs.md,
# "Ego rigs"): a cascade trained only on the built-in ego-nuscenes scenario (ego-aimotive with the
# aimotive profile), evaluated on the whole imported real recording (nuScenes scene-0061, 38
# keyframes; the aiMotive night motorway, 50 frames) with the random protocol and the paper's
# decalibration ranges, beside its own synthetic test set; then each drive calibrated from a
# known decalibration of the camera mount (3 / -4 / 2 deg), the corrections averaged over the
# drive, as a user calibrates a car. The shipped models/ego-nuscenes and models/ego-aimotive
# were trained by this plan. About 15 minutes alone on 2 cores (generation 4, training 10).
#
#   radcam study run ego [--profile aimotive] [--set recorded=PATH] [--set threads=N]
#
# `recorded` is the folder holding the recordings (the project's test data: never copied into
# the repository; each has its licence in a NOTICE).
name: ego
description: an ego-rig cascade trained on radcam's data only, on the real recording of its rig
variables:
  - rig=nuscenes                       # ego-RIG is the scenario, RIG the importer
  - scene=nuscenes-scene-0061          # the recording under ${recorded}
  - recorded=../shared/recorded
  - episodes=40                        # training streets, FRAMES each
  - frames=100
  - epochs=15                          # per stage, at most (early stopping)
  - threads=2
profiles:
  - name: aimotive
    set: [rig=aimotive, scene=aimotive-motorway-night]
steps:
  - title: generate train (ego-${rig}, ${episodes} x ${frames} frames, seed 161)
    run: [generate, --scenario, "ego-${rig}", --out, "${out}/data/train", --seed, "161", --set, "sampling.episodes=${episodes}", --set, "sampling.frames_per_episode=${frames}"]
    creates: ${out}/data/train/dataset.yaml
  - title: generate val (8 x 50 frames, seed 162)
    run: [generate, --scenario, "ego-${rig}", --out, "${out}/data/val", --seed, "162", --set, sampling.episodes=8, --set, sampling.frames_per_episode=50]
    creates: ${out}/data/val/dataset.yaml
  - title: generate test (4 x 50 frames, seed 163)
    run: [generate, --scenario, "ego-${rig}", --out, "${out}/data/test", --seed, "163", --set, sampling.episodes=4, --set, sampling.frames_per_episode=50]
    creates: ${out}/data/test/dataset.yaml
  - title: import ${scene}
    run: [import, --from, "${rig}", "${recorded}/${scene}", --out, "${out}/data/${rig}"]
    creates: ${out}/data/${rig}/frames.csv
  - title: train (at most ${epochs} epochs per stage)
    run: [train, --data, "${out}/data/train", --val, "${out}/data/val", --out, "${out}/model", --epochs, "${epochs}", --threads, "${threads}"]
    creates: ${out}/model/fine.pt
  - title: eval the real recording (random protocol)
    run: [eval, --data, "${out}/data/${rig}", --model, "${out}/model", --protocol, random, --seed, "2", --out, "${out}/reports/${rig}-random", --threads, "${threads}"]
    creates: ${out}/reports/${rig}-random/report.json
  - title: eval the synthetic test set (random protocol)
    run: [eval, --data, "${out}/data/test", --model, "${out}/model", --protocol, random, --seed, "2", --out, "${out}/reports/test-random", --threads, "${threads}"]
    creates: ${out}/reports/test-random/report.json
  - title: calibrate the real drive from a 3 / -4 / 2 deg decalibration
    run: [calibrate, --data, "${out}/data/${rig}", --model, "${out}/model", --decalibrate, "3,-4,2", --out, "${out}/reports/calibrate-${rig}.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-${rig}.yaml
  - title: calibrate the synthetic test drive from the same decalibration
    run: [calibrate, --data, "${out}/data/test", --model, "${out}/model", --decalibrate, "3,-4,2", --out, "${out}/reports/calibrate-test.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-test.yaml
  - title: the table of the two reports
    run: [compare, --title, "experiments/ego, ego-${rig}", --out, "${out}/table.md", --report, "${rig}, ego-${rig} model, random=${out}/reports/${rig}-random", --report, "test, ego-${rig} model, random=${out}/reports/test-random"]
index:
  - include: ${out}/table.md
  - markdown: |
      ## Calibrating the drives

      From a 3 / -4 / 2 deg decalibration of the camera mount (`radcam calibrate --decalibrate`),
      the corrections averaged over each drive. The real recording (${scene}):
  - excerpt: ${out}/reports/calibrate-${rig}.yaml
    prefixes: [frames_used, trusted, error_]
  - markdown: "The synthetic test drive:"
  - excerpt: ${out}/reports/calibrate-test.yaml
    prefixes: [frames_used, trusted, error_]
  - markdown: "## What ran"
  - timings: true
