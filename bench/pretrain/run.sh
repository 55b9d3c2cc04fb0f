#!/usr/bin/env bash
# bench/pretrain: what radcam's synthetic pretraining is worth on real sensors (real-data issue,
# part 4). Each recorded set (../shared/recorded: nuScenes scene-0061, 38 keyframes; aiMotive
# motorway at night, 50 frames) is imported and split by time: the first part to fine-tune on,
# the rest to test on. On the test part, the static protocol (the same decalibrations applied to
# every test frame) for
#   (a) a cascade trained from scratch on the real first part only,
#   (b) radcam's synthetic model fine-tuned on the real first part (--init-from),
#   (c) radcam's synthetic model as it is.
# Decalibrations are redrawn every epoch, so a few dozen frames go a long way; the test parts are
# small (13 and 20 frames): read the rows as a first measurement, not a benchmark.
#
#   bench/pretrain/run.sh [RADCAM] [OUT]       (./run bench pretrain)
#
# Environment: MODEL (the synthetic model folder; default the accuracy benchmark's cascade,
# out/bench/accuracy/model, where it exists, else bench/fine's,
# out/bench/fine/models/lr0.002-from-coarse), RECORDED (../shared/recorded), EPOCHS (per stage,
# 30), DECALS (static protocol, 50), THREADS (2). Minutes on 2 cores. Every step resumes.
set -euo pipefail
source "$(dirname "$0")/../lib.sh"
step() { bench_step pretrain "$@"; }
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/pretrain}")"
root="$(cd "$(dirname "$0")/../.." && pwd)"
if [ -z "${MODEL:-}" ]; then
  MODEL="$root/out/bench/fine/models/lr0.002-from-coarse"
  [ -f "$root/out/bench/accuracy/model/fine.pt" ] && MODEL="$root/out/bench/accuracy/model"
fi
MODEL="$(realpath "$MODEL")"
RECORDED="$(realpath "${RECORDED:-$root/../shared/recorded}")"
EPOCHS="${EPOCHS:-30}" DECALS="${DECALS:-50}" THREADS="${THREADS:-2}"
[ -f "$MODEL/fine.pt" ] || { echo "bench/pretrain: no cascade at $MODEL (set MODEL)" >&2; exit 1; }
mkdir -p "$out/data"

# subset SRC DST FIRST LAST: frames FIRST..LAST (1-based, dataset order) of SRC as a dataset
# folder of its own (the listed frames; the files are links into SRC).
subset() {
  local src="$1" dst="$2" first="$3" last="$4"
  [ -f "$dst/frames.csv" ] && return
  mkdir -p "$dst"
  cp "$src/dataset.yaml" "$dst/"
  for sub in images radar truth; do [ -d "$src/$sub" ] && ln -sfn "$src/$sub" "$dst/$sub"; done
  { head -n 1 "$src/frames.csv"; sed -n "$((first + 1)),$((last + 1))p" "$src/frames.csv"; } \
    >"$dst/frames.csv.tmp"
  mv "$dst/frames.csv.tmp" "$dst/frames.csv"
}

declare -A from=([nuscenes]=nuscenes-scene-0061 [aimotive]=aimotive-motorway-night)
declare -A split=([nuscenes]="25 38" [aimotive]="30 50")
for set in nuscenes aimotive; do
  src="$out/data/$set"
  if [ ! -f "$src/frames.csv" ]; then
    step "import $set"
    "$radcam" import --from "$set" "$RECORDED/${from[$set]}" --out "$src"
  fi
  read -r cut total <<<"${split[$set]}"
  subset "$src" "$out/data/$set-train" 1 "$cut"
  subset "$src" "$out/data/$set-test" $((cut + 1)) "$total"
  for variant in scratch pretrained; do
    model="$out/models/$set-$variant"
    [ -f "$model/fine.pt" ] && continue
    step "$set, $variant: the cascade on frames 1-$cut, $EPOCHS epochs per stage"
    extra=()
    [ "$variant" = pretrained ] && extra=(--init-from "$MODEL")
    [ -f "$model/coarse/state.yaml" ] && extra+=(--resume)
    # Validation on the training frames (fixed decalibrations, not the training draws): the
    # test frames stay unseen.
    "$radcam" train --data "$out/data/$set-train" --val "$out/data/$set-train" --out "$model" \
      --epochs "$EPOCHS" --threads "$THREADS" "${extra[@]}"
  done
  for variant in scratch pretrained synthetic; do
    model="$out/models/$set-$variant" && [ "$variant" = synthetic ] && model="$MODEL"
    report="$out/reports/$set-$variant"
    [ -f "$report/report.json" ] && [ "$report/report.json" -nt "$model/fine.pt" ] && continue
    step "$set, $variant: static protocol on frames $((cut + 1))-$total"
    "$radcam" eval --data "$out/data/$set-test" --model "$model" --protocol static \
      --decalibrations "$DECALS" --out "$report" --threads "$THREADS"
  done
done

rows=()
for set in nuscenes aimotive; do
  rows+=(--report "$set (a) from scratch=$out/reports/$set-scratch")
  rows+=(--report "$set (b) synthetic + fine-tuned=$out/reports/$set-pretrained")
  rows+=(--report "$set (c) synthetic only=$out/reports/$set-synthetic")
done
"$radcam" compare "${rows[@]}" --out "$out/index.md" --title "bench/pretrain ($(date -u +%F))"
printf '\nSynthetic model: %s. Fine-tuning and training from scratch: %s epochs per stage on ' \
  "$MODEL" "$EPOCHS" >>"$out/index.md"
printf 'the first frames of each set (nuScenes 1-25, aiMotive 1-30); test: the rest (26-38, ' \
  >>"$out/index.md"
printf '31-50), static protocol, %s decalibrations.\n' "$DECALS" >>"$out/index.md"
step "wrote $out/index.md"
