# Which parts of the ego rigs matter on the real recording (docs/experiments/ego-rigs.md,
# "Ablations"): the ego plan's cascade (ego-nuscenes, 40 x 100 training frames, 15 epochs per
# stage at most) trained on data with one part taken away, then measured on the real nuScenes
# scene and on the full rig's synthetic test drive (always the whole ego-nuscenes world, as the
# real car sees it). The variables hold ego-nuscenes' own values; each profile changes one part:
#   no-static-world  no street lights, signs, buildings or parked cars (drawn or reflected)
#   radar-3d         the radar measures elevation (4D) instead of nuScenes' z = 0
#   no-delay         camera and radar simultaneous (no second timestamp)
# About 17 minutes a profile alone on 2 cores; every step resumes. --set train_seed=2 (with
# another --out) gives the run-to-run noise to read the differences against.
#
#   radcam study run ego-ablation [--profile NAME] [--set recorded=PATH] [--set threads=N]
name: ego-ablation
description: the ego-nuscenes cascade trained without one part of the rig's world, on the real recording
variables:
  - recorded=../shared/recorded
  - episodes=40
  - frames=100
  - epochs=15
  - threads=2
  - train_seed=1                # the training's seed (initialisation, samples, shuffling)
  - poles_m=30                  # roadside.pole_spacing_m (0: none)
  - signs=10                    # roadside.signs_per_km
  - frontage=0.6                # roadside.building_frontage
  - parked=60                   # traffic.parked_per_km
  - zero_z=true                 # station.radar.model.zero_z
  - output_3d=false             # station.radar.model.output_3d
  - "delay={uniform: [-0.072, 0.0015]}"   # ego.camera_delay_s
profiles:
  - name: no-static-world
    set: [poles_m=0, signs=0, frontage=0, parked=0]
  - name: radar-3d
    set: [zero_z=false, output_3d=true]
  - name: no-delay
    set: [delay=0]
steps:
  - title: generate train (ego-nuscenes, ${episodes} x ${frames} frames, seed 161, the part taken away)
    run: [generate, --scenario, ego-nuscenes, --out, "${out}/data/train", --seed, "161", --set, "sampling.episodes=${episodes}", --set, "sampling.frames_per_episode=${frames}",
          --set, "roadside.pole_spacing_m=${poles_m}", --set, "roadside.signs_per_km=${signs}", --set, "roadside.building_frontage=${frontage}", --set, "traffic.parked_per_km=${parked}",
          --set, "station.radar.model.zero_z=${zero_z}", --set, "station.radar.model.output_3d=${output_3d}", --set, "ego.camera_delay_s=${delay}"]
    creates: ${out}/data/train/dataset.yaml
  - title: generate val (8 x 50 frames, seed 162, the part taken away)
    run: [generate, --scenario, ego-nuscenes, --out, "${out}/data/val", --seed, "162", --set, sampling.episodes=8, --set, sampling.frames_per_episode=50,
          --set, "roadside.pole_spacing_m=${poles_m}", --set, "roadside.signs_per_km=${signs}", --set, "roadside.building_frontage=${frontage}", --set, "traffic.parked_per_km=${parked}",
          --set, "station.radar.model.zero_z=${zero_z}", --set, "station.radar.model.output_3d=${output_3d}", --set, "ego.camera_delay_s=${delay}"]
    creates: ${out}/data/val/dataset.yaml
  - title: generate the full rig's test drive (4 x 50 frames, seed 163)
    run: [generate, --scenario, ego-nuscenes, --out, "${out}/data/test", --seed, "163", --set, sampling.episodes=4, --set, sampling.frames_per_episode=50]
    creates: ${out}/data/test/dataset.yaml
  - title: import nuScenes scene-0061
    run: [import, --from, nuscenes, "${recorded}/nuscenes-scene-0061", --out, "${out}/data/nuscenes"]
    creates: ${out}/data/nuscenes/frames.csv
  - title: train (at most ${epochs} epochs per stage)
    run: [train, --data, "${out}/data/train", --val, "${out}/data/val", --out, "${out}/model", --epochs, "${epochs}", --threads, "${threads}", --set, "seed=${train_seed}"]
    creates: ${out}/model/fine.pt
  - {title: eval the real recording (random protocol), run: [eval, --data, "${out}/data/nuscenes", --model, "${out}/model", --protocol, random, --seed, "2", --out, "${out}/reports/nuscenes-random", --threads, "${threads}"], creates: "${out}/reports/nuscenes-random/report.json"}
  - {title: eval the full rig's test drive (random protocol), run: [eval, --data, "${out}/data/test", --model, "${out}/model", --protocol, random, --seed, "2", --out, "${out}/reports/test-random", --threads, "${threads}"], creates: "${out}/reports/test-random/report.json"}
  - title: calibrate the real drive from a 3 / -4 / 2 deg decalibration
    run: [calibrate, --data, "${out}/data/nuscenes", --model, "${out}/model", --decalibrate, "3,-4,2", --out, "${out}/reports/calibrate-nuscenes.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-nuscenes.yaml
  - title: the table of the two reports
    run: [compare, --title, "experiments/ego-ablation", --out, "${out}/table.md", --report, "real nuScenes, random=${out}/reports/nuscenes-random", --report, "the full rig's test drive, random=${out}/reports/test-random"]
index:
  - include: ${out}/table.md
  - markdown: "Calibrating the real drive from 3 / -4 / 2 deg (5.35 deg), the corrections averaged:"
  - excerpt: ${out}/reports/calibrate-nuscenes.yaml
    prefixes: [frames_used, trusted, error_]
  - markdown: "## What ran"
  - timings: true
