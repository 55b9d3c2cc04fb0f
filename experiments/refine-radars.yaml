# The geometric refinement on stations whose radar is not the one the model was trained with,
# and in hard scenes (docs/experiments/accuracy.md, "The refinement on radars unlike radcam's"):
# `radcam calibrate` of one station (a9-gantry as T1: seed 203, ${frames} frames at 240x150) from a
# 5.35 deg decalibration (tilt 3, pan -4, roll 2), by the cascade alone, refined with radcam's
# 0.5 m reflection height, and refined with the height estimated (--refine-height auto), for
# each variant: one change to the station's radar or scene. Minutes on 2 cores; every step
# resumes. The table is the index.
#
#   radcam study run refine-radars [--set model=NAME_OR_FOLDER] [--set threads=N]
#
# `model` is a shipped model's name or a model folder (default: models/a9-gantry, the paper's
# single-station cascade; the record's table was made with the demo's model, out/demo/model).
name: refine-radars
description: calibrate --refine on stations with radars unlike radcam's and in hard scenes, height given and estimated
variables:
  - model=a9-gantry
  - frames=100
  - threads=2
steps:
  - title: generate the station, radcam's default radar (0.5 m)
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --out, "${out}/data/default"]
    creates: ${out}/data/default/dataset.yaml
  - {title: "default: the cascade alone", run: [calibrate, --data, "${out}/data/default", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/default-cascade.yaml"], creates: "${out}/calibrate/default-cascade.yaml"}
  - {title: "default: refined at 0.5 m", run: [calibrate, --data, "${out}/data/default", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/default-0.5.yaml"], creates: "${out}/calibrate/default-0.5.yaml"}
  - {title: "default: refined, the height estimated", run: [calibrate, --data, "${out}/data/default", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/default-auto.yaml"], creates: "${out}/calibrate/default-auto.yaml"}
  - title: generate the station, reflections 1.0 m above the road
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "station.radar.model.reflection_height_m=1.0", --out, "${out}/data/h1.0"]
    creates: ${out}/data/h1.0/dataset.yaml
  - {title: "h1.0: the cascade alone", run: [calibrate, --data, "${out}/data/h1.0", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/h1.0-cascade.yaml"], creates: "${out}/calibrate/h1.0-cascade.yaml"}
  - {title: "h1.0: refined at 0.5 m", run: [calibrate, --data, "${out}/data/h1.0", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/h1.0-0.5.yaml"], creates: "${out}/calibrate/h1.0-0.5.yaml"}
  - {title: "h1.0: refined, the height estimated", run: [calibrate, --data, "${out}/data/h1.0", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/h1.0-auto.yaml"], creates: "${out}/calibrate/h1.0-auto.yaml"}
  - title: generate the station, reflections 0.2 m above the road
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "station.radar.model.reflection_height_m=0.2", --out, "${out}/data/h0.2"]
    creates: ${out}/data/h0.2/dataset.yaml
  - {title: "h0.2: the cascade alone", run: [calibrate, --data, "${out}/data/h0.2", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/h0.2-cascade.yaml"], creates: "${out}/calibrate/h0.2-cascade.yaml"}
  - {title: "h0.2: refined at 0.5 m", run: [calibrate, --data, "${out}/data/h0.2", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/h0.2-0.5.yaml"], creates: "${out}/calibrate/h0.2-0.5.yaml"}
  - {title: "h0.2: refined, the height estimated", run: [calibrate, --data, "${out}/data/h0.2", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/h0.2-auto.yaml"], creates: "${out}/calibrate/h0.2-auto.yaml"}
  - title: generate the station, 10x the clutter (20 false detections a scan)
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "station.radar.model.clutter_mean_per_scan=20", --out, "${out}/data/clutter20"]
    creates: ${out}/data/clutter20/dataset.yaml
  - {title: "clutter20: the cascade alone", run: [calibrate, --data, "${out}/data/clutter20", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/clutter20-cascade.yaml"], creates: "${out}/calibrate/clutter20-cascade.yaml"}
  - {title: "clutter20: refined at 0.5 m", run: [calibrate, --data, "${out}/data/clutter20", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/clutter20-0.5.yaml"], creates: "${out}/calibrate/clutter20-0.5.yaml"}
  - {title: "clutter20: refined, the height estimated", run: [calibrate, --data, "${out}/data/clutter20", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/clutter20-auto.yaml"], creates: "${out}/calibrate/clutter20-auto.yaml"}
  - title: generate the station, several detections per car (up to 6, every 1.5 m)
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "station.radar.model.single_detection_length_m=2", --set, "station.radar.model.multi_detection_spacing_m=1.5", --set, "station.radar.model.max_detections_per_vehicle=6", --out, "${out}/data/multi"]
    creates: ${out}/data/multi/dataset.yaml
  - {title: "multi: the cascade alone", run: [calibrate, --data, "${out}/data/multi", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/multi-cascade.yaml"], creates: "${out}/calibrate/multi-cascade.yaml"}
  - {title: "multi: refined at 0.5 m", run: [calibrate, --data, "${out}/data/multi", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/multi-0.5.yaml"], creates: "${out}/calibrate/multi-0.5.yaml"}
  - {title: "multi: refined, the height estimated", run: [calibrate, --data, "${out}/data/multi", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/multi-auto.yaml"], creates: "${out}/calibrate/multi-auto.yaml"}
  - title: generate the station, a 2D radar storing z = 0 (as nuScenes')
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "station.radar.model.zero_z=true", --out, "${out}/data/radar2d"]
    creates: ${out}/data/radar2d/dataset.yaml
  - {title: "radar2d: the cascade alone", run: [calibrate, --data, "${out}/data/radar2d", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/radar2d-cascade.yaml"], creates: "${out}/calibrate/radar2d-cascade.yaml"}
  - {title: "radar2d: refined at 0.5 m", run: [calibrate, --data, "${out}/data/radar2d", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/radar2d-0.5.yaml"], creates: "${out}/calibrate/radar2d-0.5.yaml"}
  - {title: "radar2d: refined, the height estimated", run: [calibrate, --data, "${out}/data/radar2d", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/radar2d-auto.yaml"], creates: "${out}/calibrate/radar2d-auto.yaml"}
  - title: generate the station, low sun (6:30, long shadows)
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "environment.time_of_day_h=6.5", --out, "${out}/data/lowsun"]
    creates: ${out}/data/lowsun/dataset.yaml
  - {title: "lowsun: the cascade alone", run: [calibrate, --data, "${out}/data/lowsun", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/lowsun-cascade.yaml"], creates: "${out}/calibrate/lowsun-cascade.yaml"}
  - {title: "lowsun: refined at 0.5 m", run: [calibrate, --data, "${out}/data/lowsun", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/lowsun-0.5.yaml"], creates: "${out}/calibrate/lowsun-0.5.yaml"}
  - {title: "lowsun: refined, the height estimated", run: [calibrate, --data, "${out}/data/lowsun", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/lowsun-auto.yaml"], creates: "${out}/calibrate/lowsun-auto.yaml"}
  - title: generate the station, dusk (20:30, the vehicles' lights)
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "environment.time_of_day_h=20.5", --out, "${out}/data/dusk"]
    creates: ${out}/data/dusk/dataset.yaml
  - {title: "dusk: the cascade alone", run: [calibrate, --data, "${out}/data/dusk", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/dusk-cascade.yaml"], creates: "${out}/calibrate/dusk-cascade.yaml"}
  - {title: "dusk: refined at 0.5 m", run: [calibrate, --data, "${out}/data/dusk", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/dusk-0.5.yaml"], creates: "${out}/calibrate/dusk-0.5.yaml"}
  - {title: "dusk: refined, the height estimated", run: [calibrate, --data, "${out}/data/dusk", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/dusk-auto.yaml"], creates: "${out}/calibrate/dusk-auto.yaml"}
  - title: generate the station, night (23:00, the vehicles' lights)
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "environment.time_of_day_h=23", --out, "${out}/data/night"]
    creates: ${out}/data/night/dataset.yaml
  - {title: "night: the cascade alone", run: [calibrate, --data, "${out}/data/night", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/night-cascade.yaml"], creates: "${out}/calibrate/night-cascade.yaml"}
  - {title: "night: refined at 0.5 m", run: [calibrate, --data, "${out}/data/night", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/night-0.5.yaml"], creates: "${out}/calibrate/night-0.5.yaml"}
  - {title: "night: refined, the height estimated", run: [calibrate, --data, "${out}/data/night", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/night-auto.yaml"], creates: "${out}/calibrate/night-auto.yaml"}
  - title: generate the station, rain
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "environment.weather=rain", --out, "${out}/data/rain"]
    creates: ${out}/data/rain/dataset.yaml
  - {title: "rain: the cascade alone", run: [calibrate, --data, "${out}/data/rain", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/rain-cascade.yaml"], creates: "${out}/calibrate/rain-cascade.yaml"}
  - {title: "rain: refined at 0.5 m", run: [calibrate, --data, "${out}/data/rain", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/rain-0.5.yaml"], creates: "${out}/calibrate/rain-0.5.yaml"}
  - {title: "rain: refined, the height estimated", run: [calibrate, --data, "${out}/data/rain", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/rain-auto.yaml"], creates: "${out}/calibrate/rain-auto.yaml"}
  - title: generate the station, dense traffic (7,500 vehicles/h per carriageway)
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "traffic.flow_forward_veh_h=7500", --set, "traffic.flow_backward_veh_h=7500", --out, "${out}/data/dense"]
    creates: ${out}/data/dense/dataset.yaml
  - {title: "dense: the cascade alone", run: [calibrate, --data, "${out}/data/dense", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/dense-cascade.yaml"], creates: "${out}/calibrate/dense-cascade.yaml"}
  - {title: "dense: refined at 0.5 m", run: [calibrate, --data, "${out}/data/dense", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/dense-0.5.yaml"], creates: "${out}/calibrate/dense-0.5.yaml"}
  - {title: "dense: refined, the height estimated", run: [calibrate, --data, "${out}/data/dense", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/dense-auto.yaml"], creates: "${out}/calibrate/dense-auto.yaml"}
index:
  - markdown: |
      # experiments/refine-radars

      `radcam calibrate` of the station by ${model}, from tilt 3, pan -4, roll 2 deg (5.35 deg
      total); total error against the truth, degrees, and the height the estimated refinement
      lowered the detections by.

      | station's radar | cascade | refined at 0.5 m | refined, height estimated |
      |---|---|---|---|
      | radcam's default radar (0.5 m) | $[${out}/calibrate/default-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/default-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/default-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/default-auto.yaml:refine_road_offset_m] m) |
      | reflections 1.0 m above the road | $[${out}/calibrate/h1.0-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/h1.0-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/h1.0-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/h1.0-auto.yaml:refine_road_offset_m] m) |
      | reflections 0.2 m above the road | $[${out}/calibrate/h0.2-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/h0.2-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/h0.2-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/h0.2-auto.yaml:refine_road_offset_m] m) |
      | 10x the clutter (20 false detections a scan) | $[${out}/calibrate/clutter20-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/clutter20-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/clutter20-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/clutter20-auto.yaml:refine_road_offset_m] m) |
      | several detections per car (up to 6, every 1.5 m) | $[${out}/calibrate/multi-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/multi-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/multi-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/multi-auto.yaml:refine_road_offset_m] m) |
      | a 2D radar storing z = 0 (as nuScenes') | $[${out}/calibrate/radar2d-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/radar2d-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/radar2d-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/radar2d-auto.yaml:refine_road_offset_m] m) |
      | low sun (6:30, long shadows) | $[${out}/calibrate/lowsun-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/lowsun-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/lowsun-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/lowsun-auto.yaml:refine_road_offset_m] m) |
      | dusk (20:30, the vehicles' lights) | $[${out}/calibrate/dusk-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/dusk-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/dusk-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/dusk-auto.yaml:refine_road_offset_m] m) |
      | night (23:00, the vehicles' lights) | $[${out}/calibrate/night-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/night-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/night-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/night-auto.yaml:refine_road_offset_m] m) |
      | rain | $[${out}/calibrate/rain-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/rain-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/rain-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/rain-auto.yaml:refine_road_offset_m] m) |
      | dense traffic (7,500 vehicles/h per carriageway) | $[${out}/calibrate/dense-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/dense-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/dense-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/dense-auto.yaml:refine_road_offset_m] m) |
  - markdown: "## What ran"
  - timings: true
