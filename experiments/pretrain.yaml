# What radcam's synthetic data is worth on real sensors once a few real frames are had (docs/
# experiments/ego-rigs.md, "What radcam's ego-rig data is worth"): each recorded set (nuScenes
# scene-0061, 38 keyframes; the aiMotive night motorway, 50 frames) split by time, the first
# part to train on, the rest to test on with the static protocol (the same decalibrations
# applied to every test frame), for
#   (a) a cascade trained from scratch on the real first part only,
#   (b) the synthetic model fine-tuned on the real first part (--init-from),
#   (c) the synthetic model as it is.
# Decalibrations are redrawn every epoch, samples_per_frame of them from each frame (since
# 2026-12-25; before, one: aiMotive's 22 samples an epoch and 8 to stop on), so a few dozen
# frames go a long way; the test parts are small (13 and 20 frames): read the rows as a first
# measurement, not a benchmark. Training stops
# early on the first part's last quarter (nuScenes 20-25, aiMotive 23-30; since 2026-12-25:
# before, validation was on the training frames themselves, which let a fine-tuning fit them for
# its whole budget); the test frames stay unseen. Minutes on 2 cores; every step resumes.
#
#   radcam study run pretrain [--set model=NAME_OR_FOLDER] [--set recorded=PATH]
#
# `model` is the synthetic model (a shipped name or a model folder; default models/ego-nuscenes,
# which the record uses for both sets). `recorded` is the folder holding the recordings (the
# project's test data: never copied into the repository; each has its licence in a NOTICE).
name: pretrain
description: synthetic pretraining on the real recordings split by time, from scratch / fine-tuned / synthetic only
variables:
  - model=ego-nuscenes
  - recorded=../shared/recorded
  - epochs=30                # per stage, at most (early stopping)
  - samples_per_frame=20     # decalibrated samples drawn from each real frame per epoch, training and validation
  - decalibrations=50        # the static protocol's
  - threads=2
steps:
  - title: import nuScenes scene-0061, frames 1-19 (train, the first part less its last quarter)
    run: [import, --from, nuscenes, "${recorded}/nuscenes-scene-0061", --frames, "1-19", --out, "${out}/data/nuscenes-fit"]
    creates: ${out}/data/nuscenes-fit/frames.csv
  - title: import nuScenes scene-0061, frames 20-25 (validation, for early stopping)
    run: [import, --from, nuscenes, "${recorded}/nuscenes-scene-0061", --frames, "20-25", --out, "${out}/data/nuscenes-val"]
    creates: ${out}/data/nuscenes-val/frames.csv
  - title: import nuScenes scene-0061, frames 26-38 (test)
    run: [import, --from, nuscenes, "${recorded}/nuscenes-scene-0061", --frames, "26-38", --out, "${out}/data/nuscenes-test"]
    creates: ${out}/data/nuscenes-test/frames.csv
  - title: "nuscenes: from scratch on frames 1-19 (early stopping on 20-25), at most ${epochs} epochs per stage"
    run: [train, --data, "${out}/data/nuscenes-fit", --val, "${out}/data/nuscenes-val", --out, "${out}/models/nuscenes-scratch", --epochs, "${epochs}", --threads, "${threads}", --set, "samples_per_frame=${samples_per_frame}"]
    creates: ${out}/models/nuscenes-scratch/fine.pt
  - title: "nuscenes: ${model} fine-tuned on frames 1-19 (early stopping on 20-25), at most ${epochs} epochs per stage"
    run: [train, --data, "${out}/data/nuscenes-fit", --val, "${out}/data/nuscenes-val", --out, "${out}/models/nuscenes-pretrained", --epochs, "${epochs}", --threads, "${threads}", --set, "samples_per_frame=${samples_per_frame}", --init-from, "${model}"]
    creates: ${out}/models/nuscenes-pretrained/fine.pt
  - {title: "nuscenes, scratch: static protocol on frames 26-38", run: [eval, --data, "${out}/data/nuscenes-test", --model, "${out}/models/nuscenes-scratch", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/nuscenes-scratch", --threads, "${threads}"], creates: "${out}/reports/nuscenes-scratch/report.json"}
  - {title: "nuscenes, pretrained: static protocol on frames 26-38", run: [eval, --data, "${out}/data/nuscenes-test", --model, "${out}/models/nuscenes-pretrained", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/nuscenes-pretrained", --threads, "${threads}"], creates: "${out}/reports/nuscenes-pretrained/report.json"}
  - {title: "nuscenes, synthetic: static protocol on frames 26-38", run: [eval, --data, "${out}/data/nuscenes-test", --model, "${model}", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/nuscenes-synthetic", --threads, "${threads}"], creates: "${out}/reports/nuscenes-synthetic/report.json"}
  - {title: "nuscenes, pretrained, each frame's pan from the car's motion (eval --pan-from-motion)", run: [eval, --data, "${out}/data/nuscenes-test", --model, "${out}/models/nuscenes-pretrained", --protocol, static, --decalibrations, "${decalibrations}", --pan-from-motion, --out, "${out}/reports/nuscenes-pretrained-motion", --threads, "${threads}"], creates: "${out}/reports/nuscenes-pretrained-motion/report.json"}
  - {title: "nuscenes, synthetic, each frame's pan from the car's motion (eval --pan-from-motion)", run: [eval, --data, "${out}/data/nuscenes-test", --model, "${model}", --protocol, static, --decalibrations, "${decalibrations}", --pan-from-motion, --out, "${out}/reports/nuscenes-synthetic-motion", --threads, "${threads}"], creates: "${out}/reports/nuscenes-synthetic-motion/report.json"}
  - title: import the aiMotive night motorway, frames 1-22 (train, the first part less its last quarter)
    run: [import, --from, aimotive, "${recorded}/aimotive-motorway-night", --frames, "1-22", --out, "${out}/data/aimotive-fit"]
    creates: ${out}/data/aimotive-fit/frames.csv
  - title: import the aiMotive night motorway, frames 23-30 (validation, for early stopping)
    run: [import, --from, aimotive, "${recorded}/aimotive-motorway-night", --frames, "23-30", --out, "${out}/data/aimotive-val"]
    creates: ${out}/data/aimotive-val/frames.csv
  - title: import the aiMotive night motorway, frames 31-50 (test)
    run: [import, --from, aimotive, "${recorded}/aimotive-motorway-night", --frames, "31-50", --out, "${out}/data/aimotive-test"]
    creates: ${out}/data/aimotive-test/frames.csv
  - title: "aimotive: from scratch on frames 1-22 (early stopping on 23-30), at most ${epochs} epochs per stage"
    run: [train, --data, "${out}/data/aimotive-fit", --val, "${out}/data/aimotive-val", --out, "${out}/models/aimotive-scratch", --epochs, "${epochs}", --threads, "${threads}", --set, "samples_per_frame=${samples_per_frame}"]
    creates: ${out}/models/aimotive-scratch/fine.pt
  - title: "aimotive: ${model} fine-tuned on frames 1-22 (early stopping on 23-30), at most ${epochs} epochs per stage"
    run: [train, --data, "${out}/data/aimotive-fit", --val, "${out}/data/aimotive-val", --out, "${out}/models/aimotive-pretrained", --epochs, "${epochs}", --threads, "${threads}", --set, "samples_per_frame=${samples_per_frame}", --init-from, "${model}"]
    creates: ${out}/models/aimotive-pretrained/fine.pt
  - {title: "aimotive, scratch: static protocol on frames 31-50", run: [eval, --data, "${out}/data/aimotive-test", --model, "${out}/models/aimotive-scratch", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/aimotive-scratch", --threads, "${threads}"], creates: "${out}/reports/aimotive-scratch/report.json"}
  - {title: "aimotive, pretrained: static protocol on frames 31-50", run: [eval, --data, "${out}/data/aimotive-test", --model, "${out}/models/aimotive-pretrained", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/aimotive-pretrained", --threads, "${threads}"], creates: "${out}/reports/aimotive-pretrained/report.json"}
  - {title: "aimotive, synthetic: static protocol on frames 31-50", run: [eval, --data, "${out}/data/aimotive-test", --model, "${model}", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/aimotive-synthetic", --threads, "${threads}"], creates: "${out}/reports/aimotive-synthetic/report.json"}
  - {title: "aimotive, pretrained, each frame's pan from the car's motion (eval --pan-from-motion)", run: [eval, --data, "${out}/data/aimotive-test", --model, "${out}/models/aimotive-pretrained", --protocol, static, --decalibrations, "${decalibrations}", --pan-from-motion, --out, "${out}/reports/aimotive-pretrained-motion", --threads, "${threads}"], creates: "${out}/reports/aimotive-pretrained-motion/report.json"}
  - {title: "aimotive, synthetic, each frame's pan from the car's motion (eval --pan-from-motion)", run: [eval, --data, "${out}/data/aimotive-test", --model, "${model}", --protocol, static, --decalibrations, "${decalibrations}", --pan-from-motion, --out, "${out}/reports/aimotive-synthetic-motion", --threads, "${threads}"], creates: "${out}/reports/aimotive-synthetic-motion/report.json"}
  - {title: "nuscenes, pretrained, each frame's roll from its verticals and pan from the motion", run: [eval, --data, "${out}/data/nuscenes-test", --model, "${out}/models/nuscenes-pretrained", --protocol, static, --decalibrations, "${decalibrations}", --roll-from-verticals, --pan-from-motion, --out, "${out}/reports/nuscenes-pretrained-verticals", --threads, "${threads}"], creates: "${out}/reports/nuscenes-pretrained-verticals/report.json"}
  - {title: "nuscenes, synthetic, each frame's roll from its verticals and pan from the motion", run: [eval, --data, "${out}/data/nuscenes-test", --model, "${model}", --protocol, static, --decalibrations, "${decalibrations}", --roll-from-verticals, --pan-from-motion, --out, "${out}/reports/nuscenes-synthetic-verticals", --threads, "${threads}"], creates: "${out}/reports/nuscenes-synthetic-verticals/report.json"}
  - {title: "aimotive, pretrained, each frame's roll from its verticals and pan from the motion", run: [eval, --data, "${out}/data/aimotive-test", --model, "${out}/models/aimotive-pretrained", --protocol, static, --decalibrations, "${decalibrations}", --roll-from-verticals, --pan-from-motion, --out, "${out}/reports/aimotive-pretrained-verticals", --threads, "${threads}"], creates: "${out}/reports/aimotive-pretrained-verticals/report.json"}
  - {title: "aimotive, synthetic, each frame's roll from its verticals and pan from the motion", run: [eval, --data, "${out}/data/aimotive-test", --model, "${model}", --protocol, static, --decalibrations, "${decalibrations}", --roll-from-verticals, --pan-from-motion, --out, "${out}/reports/aimotive-synthetic-verticals", --threads, "${threads}"], creates: "${out}/reports/aimotive-synthetic-verticals/report.json"}
  - title: the table of the reports
    run: [compare, --title, "experiments/pretrain, ${model} on the real recordings split by time", --out, "${out}/table.md",
          --report, "nuscenes (a) from scratch=${out}/reports/nuscenes-scratch",
          --report, "nuscenes (b) synthetic + fine-tuned=${out}/reports/nuscenes-pretrained",
          --report, "nuscenes (c) synthetic only=${out}/reports/nuscenes-synthetic",
          --report, "aimotive (a) from scratch=${out}/reports/aimotive-scratch",
          --report, "aimotive (b) synthetic + fine-tuned=${out}/reports/aimotive-pretrained",
          --report, "aimotive (c) synthetic only=${out}/reports/aimotive-synthetic",
          --report, "nuscenes (b) + the pan from the motion=${out}/reports/nuscenes-pretrained-motion",
          --report, "nuscenes (c) + the pan from the motion=${out}/reports/nuscenes-synthetic-motion",
          --report, "aimotive (b) + the pan from the motion=${out}/reports/aimotive-pretrained-motion",
          --report, "aimotive (c) + the pan from the motion=${out}/reports/aimotive-synthetic-motion",
          --report, "nuscenes (b) + the roll from the verticals and the pan from the motion=${out}/reports/nuscenes-pretrained-verticals",
          --report, "nuscenes (c) + the roll from the verticals and the pan from the motion=${out}/reports/nuscenes-synthetic-verticals",
          --report, "aimotive (b) + the roll from the verticals and the pan from the motion=${out}/reports/aimotive-pretrained-verticals",
          --report, "aimotive (c) + the roll from the verticals and the pan from the motion=${out}/reports/aimotive-synthetic-verticals"]
index:
  - include: ${out}/table.md
  - markdown: |
      ## Set-up

      The synthetic model: ${model}. Fine-tuning and training from scratch: at most ${epochs}
      epochs per stage, ${samples_per_frame} decalibrated samples of each frame, on the first frames of each set (nuScenes 1-19, aiMotive 1-22), stopping
      early on the rest of the first part (20-25, 23-30); test: the
      rest (26-38, 31-50), static protocol, ${decalibrations} decalibrations. The plan:
      experiments/pretrain.yaml.
  - say: |
      (b) ${model} fine-tuned on the first real frames: nuScenes $[${out}/reports/nuscenes-pretrained/report.json:stages.fine.total] deg, aiMotive $[${out}/reports/aimotive-pretrained/report.json:stages.fine.total] deg; (c) as it is: $[${out}/reports/nuscenes-synthetic/report.json:stages.fine.total] and $[${out}/reports/aimotive-synthetic/report.json:stages.fine.total] deg (static protocol; initial $[${out}/reports/nuscenes-synthetic/report.json:stages.initial.total]).
  - markdown: "## What ran"
  - timings: true
