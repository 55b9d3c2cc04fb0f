# The study radcam exists for (docs/experiments/generalisation.md): the same network trained on
# the same number of frames for the same epochs, once on the default station only and once on
# the randomised stations of perspectives (20 stations), both measured on T2 (the unseen
# a9-gantry-b) and on T3, a station neither saw (a perspectives draw from a seed no training
# episode used), with the random and the static protocol. Runs are bounded by epochs and early
# stopping (bench/generalisation/run.sh bounded them by minutes per stage), so other work on the
# machine costs time, not accuracy. Hours on 2 cores; every step resumes.
#
#   radcam study run generalisation [--set frames_per_station=N --set frames=20N] [--set threads=N]
name: generalisation
description: one station against randomised perspectives, same frames and epochs, on two unseen stations
variables:
  - frames=10000             # training frames of the default-station model ...
  - frames_per_station=500   # ... and of each of the 20 perspectives stations (frames / 20)
  - test_frames=2600
  - epochs=30                # per stage, at most (early stopping)
  - decalibrations=50        # the static protocol's
  - threads=2
steps:
  - title: generate the default station's training frames (${frames}, seed 301)
    run: [generate, --scenario, a9-gantry, --out, "${out}/data/default-train", --frames, "${frames}", --seed, "301", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/default-train/dataset.yaml
  - title: generate its validation frames (800, seed 302)
    run: [generate, --scenario, a9-gantry, --out, "${out}/data/default-val", --frames, "800", --seed, "302", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/default-val/dataset.yaml
  - title: generate perspectives training frames (20 x ${frames_per_station}, seed 303)
    run: [generate, --scenario, perspectives, --out, "${out}/data/persp-train", --frames, "${frames_per_station}", --seed, "303", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/persp-train/dataset.yaml
  - title: generate its validation frames (20 x 40, seed 304)
    run: [generate, --scenario, perspectives, --out, "${out}/data/persp-val", --frames, "40", --seed, "304", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/persp-val/dataset.yaml
  - title: generate T2 (a9-gantry-b, seed 305)
    run: [generate, --scenario, a9-gantry-b, --out, "${out}/data/T2", --frames, "${test_frames}", --seed, "305", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/T2/dataset.yaml
  - title: generate T3 (one perspectives station from a seed no training set used, 9305)
    run: [generate, --scenario, perspectives, --out, "${out}/data/T3", --frames, "${test_frames}", --seed, "9305", --set, sampling.episodes=1, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/T3/dataset.yaml
  - title: train on the default station (at most ${epochs} epochs per stage)
    run: [train, --data, "${out}/data/default-train", --val, "${out}/data/default-val", --out, "${out}/model-default", --epochs, "${epochs}", --threads, "${threads}"]
    creates: ${out}/model-default/fine.pt
  - title: train on the perspectives stations (at most ${epochs} epochs per stage)
    run: [train, --data, "${out}/data/persp-train", --val, "${out}/data/persp-val", --out, "${out}/model-persp", --epochs, "${epochs}", --threads, "${threads}"]
    creates: ${out}/model-persp/fine.pt
  - {title: "the default model on T2, random protocol", run: [eval, --data, "${out}/data/T2", --model, "${out}/model-default", --protocol, random, --out, "${out}/reports/default-T2-random", --threads, "${threads}"], creates: "${out}/reports/default-T2-random/report.json"}
  - {title: "the default model on T2, static protocol", run: [eval, --data, "${out}/data/T2", --model, "${out}/model-default", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/default-T2-static", --threads, "${threads}"], creates: "${out}/reports/default-T2-static/report.json"}
  - {title: "the default model on T3, random protocol", run: [eval, --data, "${out}/data/T3", --model, "${out}/model-default", --protocol, random, --out, "${out}/reports/default-T3-random", --threads, "${threads}"], creates: "${out}/reports/default-T3-random/report.json"}
  - {title: "the default model on T3, static protocol", run: [eval, --data, "${out}/data/T3", --model, "${out}/model-default", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/default-T3-static", --threads, "${threads}"], creates: "${out}/reports/default-T3-static/report.json"}
  - {title: "the persp model on T2, random protocol", run: [eval, --data, "${out}/data/T2", --model, "${out}/model-persp", --protocol, random, --out, "${out}/reports/persp-T2-random", --threads, "${threads}"], creates: "${out}/reports/persp-T2-random/report.json"}
  - {title: "the persp model on T2, static protocol", run: [eval, --data, "${out}/data/T2", --model, "${out}/model-persp", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/persp-T2-static", --threads, "${threads}"], creates: "${out}/reports/persp-T2-static/report.json"}
  - {title: "the persp model on T3, random protocol", run: [eval, --data, "${out}/data/T3", --model, "${out}/model-persp", --protocol, random, --out, "${out}/reports/persp-T3-random", --threads, "${threads}"], creates: "${out}/reports/persp-T3-random/report.json"}
  - {title: "the persp model on T3, static protocol", run: [eval, --data, "${out}/data/T3", --model, "${out}/model-persp", --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/persp-T3-static", --threads, "${threads}"], creates: "${out}/reports/persp-T3-static/report.json"}
  - title: the table of the reports
    run: [compare, --title, "experiments/generalisation", --out, "${out}/table.md",
          --report, "trained on default, T2 random=${out}/reports/default-T2-random",
          --report, "trained on default, T2 static=${out}/reports/default-T2-static",
          --report, "trained on default, T3 random=${out}/reports/default-T3-random",
          --report, "trained on default, T3 static=${out}/reports/default-T3-static",
          --report, "trained on persp, T2 random=${out}/reports/persp-T2-random",
          --report, "trained on persp, T2 static=${out}/reports/persp-T2-static",
          --report, "trained on persp, T3 random=${out}/reports/persp-T3-random",
          --report, "trained on persp, T3 static=${out}/reports/persp-T3-static"]
index:
  - include: ${out}/table.md
  - markdown: |
      ## Set-up

      ${frames} training frames of the default station against 20 x ${frames_per_station} of the
      perspectives stations, at most ${epochs} epochs per stage with early stopping, ${test_frames}
      test frames each, ${decalibrations} decalibrations in the static protocol. The plan:
      experiments/generalisation.yaml.
  - say: |
      On T3, a station neither model saw: trained on the default station $[${out}/reports/default-T3-random/report.json:stages.fine.total] deg, on perspectives $[${out}/reports/persp-T3-random/report.json:stages.fine.total] deg (random protocol, fine stage; initial $[${out}/reports/persp-T3-random/report.json:stages.initial.total]).
  - markdown: "## What ran"
  - timings: true
