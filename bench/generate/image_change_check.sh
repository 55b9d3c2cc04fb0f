#!/usr/bin/env bash
# bench/generate/image_change_check.sh: does a change to the generated images change what a
# network learns? The demo's regime (a9-gantry at 240x150: 6,000 training frames of seed 101,
# 500 validation frames of seed 102, T1 of 1,000 frames of seed 103 with its later traffic; 5
# epochs per stage) trained on images made with setting A and with setting B, and once more on
# B with another training seed for the run-to-run noise; each model evaluated on both T1s
# (random protocol, --seed 2). Resumes where it stopped (generate and train resume themselves).
#
#   bench/generate/image_change_check.sh RADCAM OUT 'A_SET' 'B_SET'
#
# e.g. the ground-per-pixel change: ... build/radcam out/bench/gpp-check
#   'sampling.ground_per_pixel=false' 'sampling.ground_per_pixel=true'
set -euo pipefail
radcam="$(realpath "$1")" out="$2" a_set="$3" b_set="$4"
mkdir -p "$out"
gen() {  # gen DIR SEED FRAMES SET [more --set ...]
  local dir=$1 seed=$2 n=$3 set=$4
  shift 4
  "$radcam" generate --scenario a9-gantry --out "$dir" --frames "$n" --seed "$seed" \
    --set sampling.image_width_px=240 --set sampling.image_height_px=150 --set "$set" "$@" >/dev/null
}
for v in A B; do
  set="$a_set"
  [ "$v" = B ] && set="$b_set"
  gen "$out/$v/train" 101 6000 "$set"
  gen "$out/$v/val" 102 500 "$set"
  gen "$out/$v/T1" 103 1000 "$set" --set traffic.warmup_s=900
done
for m in A-seed1 B-seed1 B-seed2; do
  v="${m%-seed*}" seed="${m#*-seed}"
  [ -f "$out/model-$m/fine.pt" ] || "$radcam" train --data "$out/$v/train" --val "$out/$v/val" \
    --out "$out/model-$m" --epochs 5 --seed "$seed" --threads 2 >"$out/train-$m.log" 2>&1
  for t in A B; do
    [ -f "$out/reports/$m-on-$t/report.json" ] || "$radcam" eval --data "$out/$t/T1" \
      --model "$out/model-$m" --protocol random --seed 2 --out "$out/reports/$m-on-$t" \
      --threads 2 >/dev/null 2>&1
  done
done
reports=()
for m in A-seed1 B-seed1 B-seed2; do
  for t in A B; do reports+=(--report "$m on $t=$out/reports/$m-on-$t"); done
done
"$radcam" compare --title "image change check: A = $a_set, B = $b_set" --out "$out/table.md" "${reports[@]}"
cat "$out/table.md"
