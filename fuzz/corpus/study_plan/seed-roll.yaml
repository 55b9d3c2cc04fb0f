# Is roll in radcam's data, and what lets the network learn it? (docs/experiments/roll.md)
# Coarse-only trainings on the same a9-gantry data, each with another decalibration regime:
#   a  tilt = pan = 0, roll U(+-5 deg): can roll be learnt at all?
#   b  tilt, pan U(+-1 deg), roll U(+-5 deg): the paper's post-coarse regime, what the fine net sees
#   c  as b, with roll's error weighted 3x in the loss (loss_axis_weights [1, 1, 3])
#   d  as b, with the geodesic loss instead of the Euclidean quaternion distance
#   e  tilt, pan U(+-0.3 deg), roll U(+-5 deg): what a third stage for roll would see after a fine stage at the paper's accuracy
# An hour or more per experiment on 2 cores; every step resumes (the trainings with --resume,
# so a folder of bench/roll/run.sh's earlier runs continues too). The index has each
# experiment's validation log and learning curves.
#
#   radcam study run roll [--set frames=N] [--set epochs=N] [--set threads=N]
name: roll
description: coarse-only trainings under other decalibration regimes, how far and how fast roll is learnt
variables:
  - frames=3000              # training frames (a9-gantry seed 301)
  - val_frames=400           # validation frames (seed 302)
  - epochs=40                # per experiment, at most (early stopping after 10 without improvement)
  - threads=1                # torch threads per training
steps:
  - title: generate train (a9-gantry, ${frames} frames, seed 301)
    run: [generate, --scenario, a9-gantry, --out, "${out}/data/train", --frames, "${frames}", --seed, "301", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/train/dataset.yaml
  - title: generate val (${val_frames} frames, seed 302)
    run: [generate, --scenario, a9-gantry, --out, "${out}/data/val", --frames, "${val_frames}", --seed, "302", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/val/dataset.yaml
  - title: "experiment a: coarse only, roll U(+-5), tilt and pan U(+-0), roll weight 1, euclidean loss"
    run: [train, --data, "${out}/data/train", --val, "${out}/data/val", --out, "${out}/models/a", --stage, coarse, --epochs, "${epochs}", --threads, "${threads}", --resume, --set, "sample.tilt_min_deg=0", --set, "sample.tilt_max_deg=0", --set, "sample.pan_min_deg=0", --set, "sample.pan_max_deg=0", --set, "sample.roll_min_deg=-5", --set, "sample.roll_max_deg=5", --set, "loss_axis_weights=[1, 1, 1]", --set, "loss=euclidean"]
    creates: ${out}/models/a/coarse.pt
  - title: "experiment b: coarse only, roll U(+-5), tilt and pan U(+-1), roll weight 1, euclidean loss"
    run: [train, --data, "${out}/data/train", --val, "${out}/data/val", --out, "${out}/models/b", --stage, coarse, --epochs, "${epochs}", --threads, "${threads}", --resume, --set, "sample.tilt_min_deg=-1", --set, "sample.tilt_max_deg=1", --set, "sample.pan_min_deg=-1", --set, "sample.pan_max_deg=1", --set, "sample.roll_min_deg=-5", --set, "sample.roll_max_deg=5", --set, "loss_axis_weights=[1, 1, 1]", --set, "loss=euclidean"]
    creates: ${out}/models/b/coarse.pt
  - title: "experiment c: coarse only, roll U(+-5), tilt and pan U(+-1), roll weight 3, euclidean loss"
    run: [train, --data, "${out}/data/train", --val, "${out}/data/val", --out, "${out}/models/c", --stage, coarse, --epochs, "${epochs}", --threads, "${threads}", --resume, --set, "sample.tilt_min_deg=-1", --set, "sample.tilt_max_deg=1", --set, "sample.pan_min_deg=-1", --set, "sample.pan_max_deg=1", --set, "sample.roll_min_deg=-5", --set, "sample.roll_max_deg=5", --set, "loss_axis_weights=[1, 1, 3]", --set, "loss=euclidean"]
    creates: ${out}/models/c/coarse.pt
  - title: "experiment d: coarse only, roll U(+-5), tilt and pan U(+-1), roll weight 1, geodesic loss"
    run: [train, --data, "${out}/data/train", --val, "${out}/data/val", --out, "${out}/models/d", --stage, coarse, --epochs, "${epochs}", --threads, "${threads}", --resume, --set, "sample.tilt_min_deg=-1", --set, "sample.tilt_max_deg=1", --set, "sample.pan_min_deg=-1", --set, "sample.pan_max_deg=1", --set, "sample.roll_min_deg=-5", --set, "sample.roll_max_deg=5", --set, "loss_axis_weights=[1, 1, 1]", --set, "loss=geodesic"]
    creates: ${out}/models/d/coarse.pt
  - title: "experiment e: coarse only, roll U(+-5), tilt and pan U(+-0.3), roll weight 1, euclidean loss"
    run: [train, --data, "${out}/data/train", --val, "${out}/data/val", --out, "${out}/models/e", --stage, coarse, --epochs, "${epochs}", --threads, "${threads}", --resume, --set, "sample.tilt_min_deg=-0.3", --set, "sample.tilt_max_deg=0.3", --set, "sample.pan_min_deg=-0.3", --set, "sample.pan_max_deg=0.3", --set, "sample.roll_min_deg=-5", --set, "sample.roll_max_deg=5", --set, "loss_axis_weights=[1, 1, 1]", --set, "loss=euclidean"]
    creates: ${out}/models/e/coarse.pt
index:
  - markdown: |
      # experiments/roll

      Coarse-only trainings on ${frames} training and ${val_frames} validation frames of
      a9-gantry at 240x150, at most ${epochs} epochs each; 2.5 deg of roll is the level of no
      learning (the mean |roll| of U(+-5)). Each experiment's validation log (degrees) and
      learning curves:
  - markdown: |
      ## Experiment a: tilt = pan = 0, roll U(+-5 deg): can roll be learnt at all?

      ![experiment a: learning curves](models/a/learning_curves.png)
  - excerpt: ${out}/models/a/coarse/log.csv
  - markdown: |
      ## Experiment b: tilt, pan U(+-1 deg), roll U(+-5 deg): the paper's post-coarse regime, what the fine net sees

      ![experiment b: learning curves](models/b/learning_curves.png)
  - excerpt: ${out}/models/b/coarse/log.csv
  - markdown: |
      ## Experiment c: as b, with roll's error weighted 3x in the loss (loss_axis_weights [1, 1, 3])

      ![experiment c: learning curves](models/c/learning_curves.png)
  - excerpt: ${out}/models/c/coarse/log.csv
  - markdown: |
      ## Experiment d: as b, with the geodesic loss instead of the Euclidean quaternion distance

      ![experiment d: learning curves](models/d/learning_curves.png)
  - excerpt: ${out}/models/d/coarse/log.csv
  - markdown: |
      ## Experiment e: tilt, pan U(+-0.3 deg), roll U(+-5 deg): what a third stage for roll would see after a fine stage at the paper's accuracy

      ![experiment e: learning curves](models/e/learning_curves.png)
  - excerpt: ${out}/models/e/coarse/log.csv
  - markdown: "## What ran"
  - timings: true
