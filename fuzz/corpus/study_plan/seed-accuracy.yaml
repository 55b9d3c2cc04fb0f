# The paper's experiment scaled to a CPU (docs/experiments/accuracy.md): a training set from the
# default station, test sets T1 (the same station, another seed and a later time window), T2 (the
# unseen a9-gantry-b) and T3 (a station of another kind: a 6-lane motorway in an 800 m left-hand
# curve, a 16 mm lens on a 7 m gantry, a 9.5 deg view), the cascade trained to early stopping, then
# the random protocol on T1-T3 with and without the geometric refinement, and the static +
# temporal protocol on T1. The folder layout is bench/accuracy's (data/, model/, reports/), so
# either runs on the other's folder. Hours on 2 cores: every step resumes.
#
#   radcam study run accuracy                         # models/a9-gantry's study (three stages)
#   radcam study run accuracy --profile stations      # the fixed-station generalist's
#
# The defaults are the a9-gantry study's; the variables that a9-gantry leaves at its own values
# (lens, pitch) are what the stations profile draws per station.
name: accuracy
description: the paper's experiment on a CPU, T1 / T2 / T3, random with and without refinement, static + temporal
variables:
  - threads=2
  - train_scenario=a9-gantry
  - episodes=1              # training stations
  - frames=30000            # per training station
  - train_seed=201
  - val_seed=202
  - val_episodes=1
  - val_frames=1000         # per validation station
  - test_frames=2600
  - lens=25                 # station.camera.focal_length_mm of the training and validation stations
  - pitch=5.5               # station.camera.pose.pitch_deg of them
  - epochs=60               # per stage, at most (early stopping: 10 epochs without improvement)
  - freeze=3                # freeze_rgb_after_epochs
  - fine_stages=2           # 2: coarse + fine + fine2
  - per_detection=false     # radar_per_detection
  - turn=[0, 0, 0]          # camera_turn_deg
  - decalibrations=100      # the static + temporal protocol's
profiles:
  # 48 stations of perspectives at the lenses and pitches of the paper's kind of site, cameras
  # turned per training frame, the radar input averaged over the detections.
  - name: stations
    set: [train_scenario=perspectives, train_seed=211, val_seed=212, episodes=48, frames=800, val_episodes=20, val_frames=65,
          "lens={choice: [16, 25, 35]}", "pitch={uniform: [3, 10]}", per_detection=true,
          "turn=[3, 3, 2]", decalibrations=30]
steps:
  - title: generate train (${train_scenario}, ${episodes} x ${frames} frames, seed ${train_seed})
    run: [generate, --scenario, "${train_scenario}", --out, "${out}/data/train", --frames, "${frames}", --seed, "${train_seed}",
          --set, "sampling.episodes=${episodes}", --set, "station.camera.focal_length_mm=${lens}",
          --set, "station.camera.pose.pitch_deg=${pitch}", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/train/dataset.yaml
  - title: generate val (${val_episodes} x ${val_frames} frames)
    run: [generate, --scenario, "${train_scenario}", --out, "${out}/data/val", --frames, "${val_frames}", --seed, "${val_seed}",
          --set, "sampling.episodes=${val_episodes}", --set, "station.camera.focal_length_mm=${lens}",
          --set, "station.camera.pose.pitch_deg=${pitch}", --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/val/dataset.yaml
  - title: generate T1 (a9-gantry, seed 203, a later time window)
    run: [generate, --scenario, a9-gantry, --out, "${out}/data/T1", --frames, "${test_frames}", --seed, "203", --set, traffic.warmup_s=900,
          --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/T1/dataset.yaml
  - title: generate T2 (a9-gantry-b, seed 204)
    run: [generate, --scenario, a9-gantry-b, --out, "${out}/data/T2", --frames, "${test_frames}", --seed, "204",
          --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/T2/dataset.yaml
  - title: generate T3 (a station of another kind, seed 205)
    run: [generate, --scenario, a9-gantry, --out, "${out}/data/T3", --frames, "${test_frames}", --seed, "205",
          --set, road.alignment=arc, --set, road.curve_radius_m=800, --set, road.curve_direction=left,
          --set, road.lanes_per_direction=3, --set, traffic.flow_forward_veh_h=3800, --set, traffic.flow_backward_veh_h=3800,
          --set, station.gantry_height_m=7, --set, station.camera.focal_length_mm=16, --set, station.camera.pose.pitch_deg=9.5,
          --set, sampling.image_width_px=240, --set, sampling.image_height_px=150]
    creates: ${out}/data/T3/dataset.yaml
  - title: train the cascade (at most ${epochs} epochs per stage, ${fine_stages} fine stage(s))
    run: [train, --data, "${out}/data/train", --val, "${out}/data/val", --out, "${out}/model", --epochs, "${epochs}",
          --threads, "${threads}", --set, "freeze_rgb_after_epochs=${freeze}", --set, "fine_stages=${fine_stages}",
          --set, "radar_per_detection=${per_detection}", --set, "camera_turn_deg=${turn}"]
  - {title: evaluate T1 random, run: [eval, --data, "${out}/data/T1", --model, "${out}/model", --protocol, random, --out, "${out}/reports/T1-random", --threads, "${threads}"], creates: "${out}/reports/T1-random/report.json"}
  - {title: evaluate T2 random, run: [eval, --data, "${out}/data/T2", --model, "${out}/model", --protocol, random, --out, "${out}/reports/T2-random", --threads, "${threads}"], creates: "${out}/reports/T2-random/report.json"}
  - {title: evaluate T3 random, run: [eval, --data, "${out}/data/T3", --model, "${out}/model", --protocol, random, --out, "${out}/reports/T3-random", --threads, "${threads}"], creates: "${out}/reports/T3-random/report.json"}
  - {title: evaluate T1 random refined, run: [eval, --data, "${out}/data/T1", --model, "${out}/model", --protocol, random, --refine, --out, "${out}/reports/T1-random-refined", --threads, "${threads}"], creates: "${out}/reports/T1-random-refined/report.json"}
  - {title: evaluate T2 random refined, run: [eval, --data, "${out}/data/T2", --model, "${out}/model", --protocol, random, --refine, --out, "${out}/reports/T2-random-refined", --threads, "${threads}"], creates: "${out}/reports/T2-random-refined/report.json"}
  - {title: evaluate T3 random refined, run: [eval, --data, "${out}/data/T3", --model, "${out}/model", --protocol, random, --refine, --out, "${out}/reports/T3-random-refined", --threads, "${threads}"], creates: "${out}/reports/T3-random-refined/report.json"}
  - {title: evaluate the validation stations random, run: [eval, --data, "${out}/data/val", --model, "${out}/model", --protocol, random, --out, "${out}/reports/val-random", --threads, "${threads}"], creates: "${out}/reports/val-random/report.json"}
  - {title: evaluate the validation stations random refined, run: [eval, --data, "${out}/data/val", --model, "${out}/model", --protocol, random, --refine, --out, "${out}/reports/val-random-refined", --threads, "${threads}"], creates: "${out}/reports/val-random-refined/report.json"}
  - {title: evaluate T1 static + temporal, run: [eval, --data, "${out}/data/T1", --model, "${out}/model", --protocol, temporal, --decalibrations, "${decalibrations}", --out, "${out}/reports/T1-temporal", --threads, "${threads}"], creates: "${out}/reports/T1-temporal/report.json"}
  - title: the table of the reports
    run: [compare, --title, "experiments/accuracy, trained on ${train_scenario}", --out, "${out}/table.md",
          --report, "T1 random=${out}/reports/T1-random", --report, "T1 random, refined=${out}/reports/T1-random-refined",
          --report, "T2 random=${out}/reports/T2-random", --report, "T2 random, refined=${out}/reports/T2-random-refined",
          --report, "T3 random=${out}/reports/T3-random", --report, "T3 random, refined=${out}/reports/T3-random-refined",
          --report, "validation stations random=${out}/reports/val-random",
          --report, "validation stations random, refined=${out}/reports/val-random-refined",
          --report, "T1 static + temporal=${out}/reports/T1-temporal"]
index:
  - include: ${out}/table.md
  - markdown: |
      ## Set-up

      Trained on ${train_scenario} (${episodes} x ${frames} frames, lens ${lens} mm, pitch ${pitch} deg),
      validated on ${val_episodes} x ${val_frames} frames; at most ${epochs} epochs per stage, the
      RGB stream frozen after ${freeze}, ${fine_stages} fine stage(s), radar input averaged over the
      detections: ${per_detection}, cameras turned by ${turn} deg; ${decalibrations} decalibrations
      in the static + temporal protocol. The plan: experiments/accuracy.yaml.

      ## What ran
  - timings: true
