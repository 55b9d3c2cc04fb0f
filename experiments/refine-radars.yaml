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
  - title: generate the station, rain on a wet road (mirroring the sky)
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "environment.weather=rain", --set, "environment.road_wetness=1", --out, "${out}/data/rainwet"]
    creates: ${out}/data/rainwet/dataset.yaml
  - {title: "rainwet: the cascade alone", run: [calibrate, --data, "${out}/data/rainwet", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/rainwet-cascade.yaml"], creates: "${out}/calibrate/rainwet-cascade.yaml"}
  - {title: "rainwet: refined at 0.5 m", run: [calibrate, --data, "${out}/data/rainwet", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/rainwet-0.5.yaml"], creates: "${out}/calibrate/rainwet-0.5.yaml"}
  - {title: "rainwet: refined, the height estimated", run: [calibrate, --data, "${out}/data/rainwet", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/rainwet-auto.yaml"], creates: "${out}/calibrate/rainwet-auto.yaml"}
  - title: generate the station, dense traffic (7,500 vehicles/h per carriageway)
    run: [generate, --scenario, a9-gantry, --seed, "203", --frames, "${frames}", --set, traffic.warmup_s=900, --set, sampling.image_width_px=240, --set, sampling.image_height_px=150, --set, "traffic.flow_forward_veh_h=7500", --set, "traffic.flow_backward_veh_h=7500", --out, "${out}/data/dense"]
    creates: ${out}/data/dense/dataset.yaml
  - {title: "dense: the cascade alone", run: [calibrate, --data, "${out}/data/dense", --model, "${model}", --decalibrate, "3,-4,2", --threads, "${threads}", --force, --out, "${out}/calibrate/dense-cascade.yaml"], creates: "${out}/calibrate/dense-cascade.yaml"}
  - {title: "dense: refined at 0.5 m", run: [calibrate, --data, "${out}/data/dense", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "0.5", --threads, "${threads}", --force, --out, "${out}/calibrate/dense-0.5.yaml"], creates: "${out}/calibrate/dense-0.5.yaml"}
  - {title: "dense: refined, the height estimated", run: [calibrate, --data, "${out}/data/dense", --model, "${model}", --decalibrate, "3,-4,2", --refine, --refine-height, "auto", --threads, "${threads}", --force, --out, "${out}/calibrate/dense-auto.yaml"], creates: "${out}/calibrate/dense-auto.yaml"}
  - {title: "default: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/default", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/default-refined", --threads, "${threads}"], creates: "${out}/reports/default-refined/report.json"}
  - {title: "h1.0: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/h1.0", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/h1.0-refined", --threads, "${threads}"], creates: "${out}/reports/h1.0-refined/report.json"}
  - {title: "h0.2: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/h0.2", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/h0.2-refined", --threads, "${threads}"], creates: "${out}/reports/h0.2-refined/report.json"}
  - {title: "clutter20: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/clutter20", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/clutter20-refined", --threads, "${threads}"], creates: "${out}/reports/clutter20-refined/report.json"}
  - {title: "multi: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/multi", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/multi-refined", --threads, "${threads}"], creates: "${out}/reports/multi-refined/report.json"}
  - {title: "radar2d: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/radar2d", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/radar2d-refined", --threads, "${threads}"], creates: "${out}/reports/radar2d-refined/report.json"}
  - {title: "lowsun: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/lowsun", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/lowsun-refined", --threads, "${threads}"], creates: "${out}/reports/lowsun-refined/report.json"}
  - {title: "dusk: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/dusk", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/dusk-refined", --threads, "${threads}"], creates: "${out}/reports/dusk-refined/report.json"}
  - {title: "night: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/night", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/night-refined", --threads, "${threads}"], creates: "${out}/reports/night-refined/report.json"}
  - {title: "rain: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/rain", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/rain-refined", --threads, "${threads}"], creates: "${out}/reports/rain-refined/report.json"}
  - {title: "rainwet: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/rainwet", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/rainwet-refined", --threads, "${threads}"], creates: "${out}/reports/rainwet-refined/report.json"}
  - {title: "dense: per frame, eval --refine (random protocol)", run: [eval, --data, "${out}/data/dense", --model, "${model}", --protocol, random, --refine, --seed, "2", --out, "${out}/reports/dense-refined", --threads, "${threads}"], creates: "${out}/reports/dense-refined/report.json"}
  - {title: "default: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/default", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/default-auto", --threads, "${threads}"], creates: "${out}/reports/default-auto/report.json"}
  - {title: "h1.0: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/h1.0", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/h1.0-auto", --threads, "${threads}"], creates: "${out}/reports/h1.0-auto/report.json"}
  - {title: "h0.2: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/h0.2", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/h0.2-auto", --threads, "${threads}"], creates: "${out}/reports/h0.2-auto/report.json"}
  - {title: "clutter20: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/clutter20", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/clutter20-auto", --threads, "${threads}"], creates: "${out}/reports/clutter20-auto/report.json"}
  - {title: "multi: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/multi", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/multi-auto", --threads, "${threads}"], creates: "${out}/reports/multi-auto/report.json"}
  - {title: "radar2d: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/radar2d", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/radar2d-auto", --threads, "${threads}"], creates: "${out}/reports/radar2d-auto/report.json"}
  - {title: "lowsun: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/lowsun", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/lowsun-auto", --threads, "${threads}"], creates: "${out}/reports/lowsun-auto/report.json"}
  - {title: "dusk: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/dusk", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/dusk-auto", --threads, "${threads}"], creates: "${out}/reports/dusk-auto/report.json"}
  - {title: "night: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/night", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/night-auto", --threads, "${threads}"], creates: "${out}/reports/night-auto/report.json"}
  - {title: "rain: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/rain", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/rain-auto", --threads, "${threads}"], creates: "${out}/reports/rain-auto/report.json"}
  - {title: "rainwet: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/rainwet", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/rainwet-auto", --threads, "${threads}"], creates: "${out}/reports/rainwet-auto/report.json"}
  - {title: "dense: per frame, the height estimated (eval --refine --refine-height auto)", run: [eval, --data, "${out}/data/dense", --model, "${model}", --protocol, random, --refine, --refine-height, auto, --seed, "2", --out, "${out}/reports/dense-auto", --threads, "${threads}"], creates: "${out}/reports/dense-auto/report.json"}
  - title: the table of the per-frame reports
    run: [compare, --title, "experiments/refine-radars, per frame", --out, "${out}/per-frame.md",
          --report, "radcam's default radar (0.5 m)=${out}/reports/default-refined",
          --report, "reflections 1.0 m above the road=${out}/reports/h1.0-refined",
          --report, "reflections 0.2 m above the road=${out}/reports/h0.2-refined",
          --report, "10x the clutter (20 false detections a scan)=${out}/reports/clutter20-refined",
          --report, "several detections per car (up to 6, every 1.5 m)=${out}/reports/multi-refined",
          --report, "a 2D radar storing z = 0 (as nuScenes')=${out}/reports/radar2d-refined",
          --report, "low sun (6:30, long shadows)=${out}/reports/lowsun-refined",
          --report, "dusk (20:30, the vehicles' lights)=${out}/reports/dusk-refined",
          --report, "night (23:00, the vehicles' lights)=${out}/reports/night-refined",
          --report, "rain=${out}/reports/rain-refined",
          --report, "rain on a wet road (mirroring the sky)=${out}/reports/rainwet-refined",
          --report, "dense traffic (7,500 vehicles/h per carriageway)=${out}/reports/dense-refined"]
  - title: the table of the per-frame reports, the height estimated
    run: [compare, --title, "experiments/refine-radars, per frame, the height estimated", --out, "${out}/per-frame-auto.md",
          --report, "radcam's default radar (0.5 m)=${out}/reports/default-auto",
          --report, "reflections 1.0 m above the road=${out}/reports/h1.0-auto",
          --report, "reflections 0.2 m above the road=${out}/reports/h0.2-auto",
          --report, "10x the clutter (20 false detections a scan)=${out}/reports/clutter20-auto",
          --report, "several detections per car (up to 6, every 1.5 m)=${out}/reports/multi-auto",
          --report, "a 2D radar storing z = 0 (as nuScenes')=${out}/reports/radar2d-auto",
          --report, "low sun (6:30, long shadows)=${out}/reports/lowsun-auto",
          --report, "dusk (20:30, the vehicles' lights)=${out}/reports/dusk-auto",
          --report, "night (23:00, the vehicles' lights)=${out}/reports/night-auto",
          --report, "rain=${out}/reports/rain-auto",
          --report, "rain on a wet road (mirroring the sky)=${out}/reports/rainwet-auto",
          --report, "dense traffic (7,500 vehicles/h per carriageway)=${out}/reports/dense-auto"]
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
      | rain on a wet road (mirroring the sky) | $[${out}/calibrate/rainwet-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/rainwet-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/rainwet-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/rainwet-auto.yaml:refine_road_offset_m] m) |
      | dense traffic (7,500 vehicles/h per carriageway) | $[${out}/calibrate/dense-cascade.yaml:error_corrected_deg.total] | $[${out}/calibrate/dense-0.5.yaml:error_corrected_deg.total] | $[${out}/calibrate/dense-auto.yaml:error_corrected_deg.total] (height $[${out}/calibrate/dense-auto.yaml:refine_road_offset_m] m) |
  - markdown: |
      ## Per frame

      `radcam eval --protocol random --refine` on the same stations (each frame its own
      decalibration, refined alone against its own lower edges, kept only where the trust check
      believes it: `--refine-accept 0.9`): the cascade's fine stage beside the refined one, per
      axis. The goal: refined never worse than the cascade on any axis.
  - include: ${out}/per-frame.md
  - markdown: |
      ### Per frame, the station's reflection height estimated

      `--refine-height auto`: one frame's detections do not separate the reflection height from
      the tilt, a station's do, so the height is the one under which the station's frames, each
      still refined alone, fit their edges best (docs/refine.md).
  - include: ${out}/per-frame-auto.md
  - markdown: "## What ran"
  - timings: true
