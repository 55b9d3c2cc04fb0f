# radcam demo: the whole study on the built-in scenarios, as a newcomer should first see it
# (`radcam demo` runs this plan; `radcam study run demo` is the same). Training, validation and
# test set T1 from the default gantry (T1 from another time window and seed), test set T2 from
# the unseen gantry; the cascade trained on a small budget (a fixed count of epochs, capped in
# minutes for slow or busy machines); the random and static protocols on T1 and T2; a
# calibration of T1's station from a known decalibration, with and without the geometric
# refinement; and an index.md linking every table and picture. About 15 minutes of work on a
# quiet 2-core machine after the build; the quick profile (`radcam demo --quick`) is the
# integration test's plan, a minute or so.
name: demo
description: the whole study on the built-in scenarios (generate, train, eval on T1 and T2, calibrate)
variables:
  - threads=0         # torch threads per step (0: the cores other work leaves idle)
  - train_frames=6000
  - val_frames=500
  - test_frames=1000
  - epochs=5          # per stage: a fixed count, so the demo's model is the same everywhere
  - budget_minutes=8  # per stage
  - decalibrations=12 # the static protocol's
profiles:
  - name: quick
    set: [train_frames=60, val_frames=24, test_frames=120, epochs=1, budget_minutes=1, decalibrations=4]
steps:
  - title: generate train (a9-gantry, ${train_frames} frames)
    run: [generate, --scenario, a9-gantry, --out, "${out}/data/train", --frames, "${train_frames}", --seed, "101", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/train/dataset.yaml
  - title: generate val (a9-gantry, ${val_frames} frames)
    run: [generate, --scenario, a9-gantry, --out, "${out}/data/val", --frames, "${val_frames}", --seed, "102", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/val/dataset.yaml
  # T1: the same station, another seed and a later time window of the traffic.
  - title: generate T1 (a9-gantry, ${test_frames} frames)
    run: [generate, --scenario, a9-gantry, --out, "${out}/data/T1", --frames, "${test_frames}", --seed, "103", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, traffic.warmup_s=900]
    creates: ${out}/data/T1/dataset.yaml
  - title: generate T2 (a9-gantry-b, ${test_frames} frames)
    run: [generate, --scenario, a9-gantry-b, --out, "${out}/data/T2", --frames, "${test_frames}", --seed, "104", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/T2/dataset.yaml
  # An interrupted training resumes from its checkpoints when the same command runs again.
  - title: train the cascade (${epochs} epochs per stage, at most ${budget_minutes} min each)
    run: [train, --data, "${out}/data/train", --val, "${out}/data/val", --out, "${out}/model", --epochs, "${epochs}", --budget-minutes, "${budget_minutes}", --threads, "${threads}"]
    creates: ${out}/model/fine.pt
  - title: evaluate random protocol on T1
    run: [eval, --data, "${out}/data/T1", --model, "${out}/model", --protocol, random, --out, "${out}/reports/T1-random", --threads, "${threads}"]
    creates: ${out}/reports/T1-random/report.json
  - title: evaluate static protocol on T1
    run: [eval, --data, "${out}/data/T1", --model, "${out}/model", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/T1-static", --threads, "${threads}"]
    creates: ${out}/reports/T1-static/report.json
  - title: evaluate random protocol on T2
    run: [eval, --data, "${out}/data/T2", --model, "${out}/model", --protocol, random, --out, "${out}/reports/T2-random", --threads, "${threads}"]
    creates: ${out}/reports/T2-random/report.json
  - title: evaluate static protocol on T2
    run: [eval, --data, "${out}/data/T2", --model, "${out}/model", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/T2-static", --threads, "${threads}"]
    creates: ${out}/reports/T2-static/report.json
  # --force: the index shows what calibrate says, trusted or not.
  - title: calibrate T1's station from a known decalibration
    run: [calibrate, --data, "${out}/data/T1", --model, "${out}/model", --decalibrate, "4,-5,2", --out, "${out}/calibrate/T1-corrected.yaml", --threads, "${threads}", --force]
    creates: ${out}/calibrate/T1-corrected.yaml
  - title: calibrate T1's station again, refined against the moving vehicles
    run: [calibrate, --data, "${out}/data/T1", --model, "${out}/model", --decalibrate, "4,-5,2", --refine, --out, "${out}/calibrate/T1-refined.yaml", --threads, "${threads}", --force]
    creates: ${out}/calibrate/T1-refined.yaml
  - title: the table of the four reports
    run: [compare, --title, radcam demo, --out, "${out}/table.md", --report, "T1 random=${out}/reports/T1-random", --report, "T1 static=${out}/reports/T1-static", --report, "T2 random=${out}/reports/T2-random", --report, "T2 static=${out}/reports/T2-static"]
index:
  # What the README's demo paragraph says, in its words: printed at the end of the run too.
  - say: >
      radcam demo: the cascade brought T1's mean total error (random protocol) from
      $[${out}/reports/T1-random/report.json:stages.initial.total] deg to
      $[${out}/reports/T1-random/report.json:stages.coarse.total] deg (coarse) and
      $[${out}/reports/T1-random/report.json:stages.fine.total] deg (fine), the unseen T2's from
      $[${out}/reports/T2-random/report.json:stages.initial.total] deg to
      $[${out}/reports/T2-random/report.json:stages.fine.total] deg; and calibrating T1's station
      from a known $[${out}/calibrate/T1-corrected.yaml:error_initial_deg.total] deg
      decalibration left $[${out}/calibrate/T1-corrected.yaml:error_corrected_deg.total] deg (the
      cascade) and $[${out}/calibrate/T1-refined.yaml:error_corrected_deg.total] deg with --refine.
  - include: ${out}/table.md
  - markdown: |
      ## Calibrating T1's station

      The cascade ran over T1's frames starting from the true extrinsic decalibrated by tilt 4,
      pan -5, roll 2 deg; the corrected extrinsic, with its error against the truth, the frames
      used, the spread of the per-frame estimates and whether calibrate trusts the result:
      [calibrate/T1-corrected.yaml](calibrate/T1-corrected.yaml):
  - excerpt: ${out}/calibrate/T1-corrected.yaml
    prefixes: [correction_, frames_used, spread_, standard_error_, frames_outside_, trusted, "# not trusted", error_]
  - markdown: |
      The same with `--refine`: the cascade's correction refined over the station's frames
      against the lower edges of its moving vehicles (`docs/refine.md` in the source tree):
      [calibrate/T1-refined.yaml](calibrate/T1-refined.yaml):
  - excerpt: ${out}/calibrate/T1-refined.yaml
    prefixes: [correction_, frames_used, spread_, standard_error_, frames_outside_, trusted, "# not trusted", refinement_, refine_, error_]
  - markdown: |
      ## Training

      [Learning curves](model/learning_curves.png), [training config](model/train.yaml), logs
      per stage in `model/coarse/log.csv` and `model/fine/log.csv`.

      ![Learning curves](model/learning_curves.png)

      ## What ran
  - timings: true
  - markdown: |
      Steps done before (an earlier run of the same plan) take no time. Datasets are in `data/`:
      training ${train_frames} frames, validation ${val_frames}, T1 and T2 ${test_frames} each,
      stored at 240x150 (the network's input size). The plan: `experiments/demo.yaml` in the
      source tree.
