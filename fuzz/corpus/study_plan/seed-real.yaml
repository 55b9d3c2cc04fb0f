# radcam's shipped models on the real recordings as they are, no training (docs/experiments/
# real-data.md): both recorded sets (nuScenes scene-0061, 38 keyframes, the ARS408 front radar;
# the aiMotive night motorway, 50 frames, the Smartmicro front radar) imported whole, each
# evaluated with the random and the static protocol by the fixed-station model (a9-gantry) and
# by both car-rig models (ego-nuscenes, ego-aimotive: each on its own rig and on the other's),
# then each drive calibrated by its own rig's model from a known decalibration of the camera
# mount (3 / -4 / 2 deg), the corrections averaged over the drive, and again with the pan from the
# car's motion (--pan-from-motion). The reports count the samples
# the trust check flags (corrections outside the trained range). Minutes on 2 cores; every step
# resumes.
#
#   radcam study run real [--set recorded=PATH] [--set threads=N]
#
# `recorded` is the folder holding the recordings (the project's test data: never copied into
# the repository; each has its licence in a NOTICE). bench/real/run.sh does the same for model
# folders of your own (MODELS).
name: real
description: the shipped models on the real nuScenes and aiMotive recordings, random and static protocols, each drive calibrated
variables:
  - recorded=../shared/recorded
  - decalibrations=50        # the static protocol's
  - threads=2
steps:
  - title: import nuScenes scene-0061
    run: [import, --from, nuscenes, "${recorded}/nuscenes-scene-0061", --out, "${out}/data/nuscenes"]
    creates: ${out}/data/nuscenes/frames.csv
  - title: import the aiMotive night motorway
    run: [import, --from, aimotive, "${recorded}/aimotive-motorway-night", --out, "${out}/data/aimotive"]
    creates: ${out}/data/aimotive/frames.csv
  - {title: nuScenes by ego-nuscenes (random), run: [eval, --data, "${out}/data/nuscenes", --model, ego-nuscenes, --protocol, random, --seed, "2", --out, "${out}/reports/nuscenes-ego-nuscenes-random", --threads, "${threads}"], creates: "${out}/reports/nuscenes-ego-nuscenes-random/report.json"}
  - {title: nuScenes by ego-nuscenes (static), run: [eval, --data, "${out}/data/nuscenes", --model, ego-nuscenes, --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/nuscenes-ego-nuscenes-static", --threads, "${threads}"], creates: "${out}/reports/nuscenes-ego-nuscenes-static/report.json"}
  - {title: nuScenes by ego-aimotive (random), run: [eval, --data, "${out}/data/nuscenes", --model, ego-aimotive, --protocol, random, --seed, "2", --out, "${out}/reports/nuscenes-ego-aimotive-random", --threads, "${threads}"], creates: "${out}/reports/nuscenes-ego-aimotive-random/report.json"}
  - {title: nuScenes by a9-gantry (random), run: [eval, --data, "${out}/data/nuscenes", --model, a9-gantry, --protocol, random, --seed, "2", --out, "${out}/reports/nuscenes-a9-gantry-random", --threads, "${threads}"], creates: "${out}/reports/nuscenes-a9-gantry-random/report.json"}
  - {title: aiMotive by ego-aimotive (random), run: [eval, --data, "${out}/data/aimotive", --model, ego-aimotive, --protocol, random, --seed, "2", --out, "${out}/reports/aimotive-ego-aimotive-random", --threads, "${threads}"], creates: "${out}/reports/aimotive-ego-aimotive-random/report.json"}
  - {title: aiMotive by ego-aimotive (static), run: [eval, --data, "${out}/data/aimotive", --model, ego-aimotive, --protocol, static, --decalibrations, "${decalibrations}", --out, "${out}/reports/aimotive-ego-aimotive-static", --threads, "${threads}"], creates: "${out}/reports/aimotive-ego-aimotive-static/report.json"}
  - {title: aiMotive by ego-nuscenes (random), run: [eval, --data, "${out}/data/aimotive", --model, ego-nuscenes, --protocol, random, --seed, "2", --out, "${out}/reports/aimotive-ego-nuscenes-random", --threads, "${threads}"], creates: "${out}/reports/aimotive-ego-nuscenes-random/report.json"}
  - {title: aiMotive by a9-gantry (random), run: [eval, --data, "${out}/data/aimotive", --model, a9-gantry, --protocol, random, --seed, "2", --out, "${out}/reports/aimotive-a9-gantry-random", --threads, "${threads}"], creates: "${out}/reports/aimotive-a9-gantry-random/report.json"}
  - title: calibrate the nuScenes drive (ego-nuscenes) from a 3 / -4 / 2 deg decalibration
    run: [calibrate, --data, "${out}/data/nuscenes", --model, ego-nuscenes, --decalibrate, "3,-4,2", --out, "${out}/reports/calibrate-nuscenes.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-nuscenes.yaml
  - title: calibrate the aiMotive drive (ego-aimotive) from the same decalibration
    run: [calibrate, --data, "${out}/data/aimotive", --model, ego-aimotive, --decalibrate, "3,-4,2", --out, "${out}/reports/calibrate-aimotive.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-aimotive.yaml
  - title: calibrate the nuScenes drive again, the pan taken from the car's motion
    run: [calibrate, --data, "${out}/data/nuscenes", --model, ego-nuscenes, --decalibrate, "3,-4,2", --pan-from-motion, --out, "${out}/reports/calibrate-nuscenes-motion.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-nuscenes-motion.yaml
  - title: calibrate the aiMotive drive again, the pan taken from the car's motion
    run: [calibrate, --data, "${out}/data/aimotive", --model, ego-aimotive, --decalibrate, "3,-4,2", --pan-from-motion, --out, "${out}/reports/calibrate-aimotive-motion.yaml", --force, --threads, "${threads}"]
    creates: ${out}/reports/calibrate-aimotive-motion.yaml
  - title: the table of the reports
    run: [compare, --title, "experiments/real, the shipped models on the real recordings", --out, "${out}/table.md",
          --report, "nuScenes, ego-nuscenes, random=${out}/reports/nuscenes-ego-nuscenes-random",
          --report, "nuScenes, ego-nuscenes, static=${out}/reports/nuscenes-ego-nuscenes-static",
          --report, "nuScenes, ego-aimotive, random=${out}/reports/nuscenes-ego-aimotive-random",
          --report, "nuScenes, a9-gantry, random=${out}/reports/nuscenes-a9-gantry-random",
          --report, "aiMotive, ego-aimotive, random=${out}/reports/aimotive-ego-aimotive-random",
          --report, "aiMotive, ego-aimotive, static=${out}/reports/aimotive-ego-aimotive-static",
          --report, "aiMotive, ego-nuscenes, random=${out}/reports/aimotive-ego-nuscenes-random",
          --report, "aiMotive, a9-gantry, random=${out}/reports/aimotive-a9-gantry-random"]
index:
  - include: ${out}/table.md
  - markdown: |
      ## Calibrating the drives

      From a 3 / -4 / 2 deg decalibration of the camera mount (`radcam calibrate --decalibrate`),
      the corrections averaged over each drive, by the model of its own rig. nuScenes scene-0061
      (ego-nuscenes):
  - excerpt: ${out}/reports/calibrate-nuscenes.yaml
    prefixes: [frames_used, trusted, error_]
  - markdown: "The aiMotive night motorway (ego-aimotive):"
  - excerpt: ${out}/reports/calibrate-aimotive.yaml
    prefixes: [frames_used, trusted, error_]
  - markdown: |
      The same drives with the pan taken from the car's motion (`--pan-from-motion`: the camera's
      direction of travel against the radar's range rates, docs/refine.md), nuScenes:
  - excerpt: ${out}/reports/calibrate-nuscenes-motion.yaml
    prefixes: [pan_from_motion, error_]
  - markdown: "aiMotive:"
  - excerpt: ${out}/reports/calibrate-aimotive-motion.yaml
    prefixes: [pan_from_motion, error_]
  - say: |
      nuScenes scene-0061 by models/ego-nuscenes: $[${out}/reports/nuscenes-ego-nuscenes-random/report.json:stages.initial.total] -> $[${out}/reports/nuscenes-ego-nuscenes-random/report.json:stages.fine.total] deg (random protocol); aiMotive by models/ego-aimotive: $[${out}/reports/aimotive-ego-aimotive-random/report.json:stages.initial.total] -> $[${out}/reports/aimotive-ego-aimotive-random/report.json:stages.fine.total] deg.
  - markdown: "## What ran"
  - timings: true
