#!/usr/bin/env bash
# bench/roll: is roll in radcam's data, and what lets the network learn it? Coarse-only trainings
# on the same a9-gantry data, each with another decalibration regime (docs/experiments/roll.md, "Roll"):
#   a  tilt = pan = 0, roll U(+-5 deg): can roll be learnt at all?
#   b  tilt, pan U(+-1 deg), roll U(+-5 deg): the paper's post-coarse regime, what the fine net sees
#   c  as b, with roll's error weighted 3x in the loss (loss_axis_weights [1, 1, 3])
#   d  as b, with the geodesic loss instead of the Euclidean quaternion distance
#   e  tilt, pan U(+-0.3 deg), roll U(+-5 deg): what a third stage for roll would see after a fine
#      stage at the paper's accuracy (0.21 / 0.32 deg)
#
#   bench/roll/run.sh [RADCAM] [OUT]       (./run bench roll)
#
# An hour or more per experiment on 2 cores. Scale with the environment: FRAMES (training frames,
# 3000), VAL_FRAMES (400), EPOCHS (at most, per experiment, 40; early stopping after 10 epochs
# without improvement ends it sooner), THREADS (torch threads, 1), EXPERIMENTS ("a b c d e"; empty:
# generate only).
# Every step resumes: run it again after an interruption and it continues where it stopped.
set -euo pipefail
radcam="$(realpath "${1:-build/radcam}")"
out="$(realpath -m "${2:-out/bench/roll}")"
FRAMES="${FRAMES:-3000}" VAL_FRAMES="${VAL_FRAMES:-400}" EPOCHS="${EPOCHS:-40}"
THREADS="${THREADS:-1}" EXPERIMENTS="${EXPERIMENTS-a b c d e}"
small=(--set sampling.image_width_px=240 --set sampling.image_height_px=150)
mkdir -p "$out/configs"
step() { printf '\n[roll %s] %s\n' "$(date -u +%H:%M:%S)" "$*" >&2; }

step "generate train ($FRAMES frames) and val ($VAL_FRAMES)"
"$radcam" generate --scenario a9-gantry --out "$out/data/train" --frames "$FRAMES" --seed 301 \
  "${small[@]}"
"$radcam" generate --scenario a9-gantry --out "$out/data/val" --frames "$VAL_FRAMES" --seed 302 \
  "${small[@]}"

config() {  # config NAME W ROLL_WEIGHT [LOSS]: roll U(+-5), tilt and pan U(+-W), roll's loss weight
  local loss="${4:-euclidean}" what=""
  [ "$loss" != euclidean ] && what=", $loss loss"
  cat >"$out/configs/$1.yaml" <<EOF
# bench/roll experiment $1: coarse stage only, roll U(+-5 deg), tilt and pan U(+-$2 deg), roll weight $3$what
sample: {tilt_min_deg: -$2, tilt_max_deg: $2, pan_min_deg: -$2, pan_max_deg: $2,
         roll_min_deg: -5, roll_max_deg: 5}
loss_axis_weights: [1, 1, $3]
loss: $loss
EOF
}
config a 0 1
config b 1 1
config c 1 3
config d 1 1 geodesic
config e 0.3 1

for e in $EXPERIMENTS; do
  model="$out/models/$e"
  [ -f "$model/coarse.pt" ] && continue
  step "experiment $e: coarse only, $(sed -n 1p "$out/configs/$e.yaml" | cut -c3-)"
  resume=()
  [ -f "$model/coarse/state.yaml" ] && resume=(--resume)
  "$radcam" train --data "$out/data/train" --val "$out/data/val" --out "$model" --stage coarse \
    --config "$out/configs/$e.yaml" --epochs "$EPOCHS" --threads "$THREADS" "${resume[@]}"
done

{
  printf '# bench/roll (%s)\n\nCoarse-only trainings on %s training and %s validation frames of ' \
    "$(date -u +%F)" "$FRAMES" "$VAL_FRAMES"
  printf 'a9-gantry at 240x150. Validation mean absolute error per epoch, degrees.\n'
  for e in $EXPERIMENTS; do
    log="$out/models/$e/coarse/log.csv"
    [ -f "$log" ] || continue
    printf '\n## Experiment %s: %s\n\n' "$e" "$(sed -n 1p "$out/configs/$e.yaml" | cut -c3-)"
    printf '| epoch | tilt | pan | roll | total | lr | s |\n|---|---|---|---|---|---|---|\n'
    tail -n +2 "$log" | awk -F, '{printf "| %d | %.2f | %.2f | %.2f | %.2f | %g | %.0f |\n",
      $1, $4, $5, $6, $7, $8, $9}'
  done
  printf '\n![Validation roll error against epoch](roll_curves.svg)\n'
} >"$out/index.md"

# The picture: validation roll error against epoch per experiment, with the 2.5 deg of no
# learning (the mean |roll| of U(+-5)). Plain SVG from the logs, no plotting library.
{
  W=640 H=320 P=50 top=3.5
  colours=("#1f77b4" "#d62728" "#2ca02c" "#9467bd" "#ff7f0e")
  printf '<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">\n' $W $H
  printf '<rect width="100%%" height="100%%" fill="white"/>\n'
  printf '<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="black"/>\n' $P 10 $((W - P - 10)) $((H - P - 10))
  y25=$(awk -v t=$top -v h=$H -v p=$P 'BEGIN{printf "%.1f", h - p - (h - p - 10) * 2.5 / t}')
  printf '<line x1="%d" x2="%d" y1="%s" y2="%s" stroke="grey" stroke-dasharray="4 3"/>\n' $P $((W - 10)) "$y25" "$y25"
  printf '<text x="%d" y="%s" fill="grey">2.5 deg: nothing learnt</text>\n' $((W - 170)) "$(awk -v y=$y25 'BEGIN{print y - 4}')"
  for tick in 0 1 2 3; do
    printf '<text x="%d" y="%s" text-anchor="end">%s</text>\n' $((P - 6)) \
      "$(awk -v t=$top -v h=$H -v p=$P -v v=$tick 'BEGIN{printf "%.1f", h - p - (h - p - 10) * v / t + 4}')" $tick
  done
  k=0
  for e in $EXPERIMENTS; do
    log="$out/models/$e/coarse/log.csv"
    [ -f "$log" ] || continue
    points=$(tail -n +2 "$log" | awk -F, -v w=$W -v h=$H -v p=$P -v t=$top -v n="$EPOCHS" \
      '{r = $6 > t ? t : $6; printf "%.1f,%.1f ", p + (w - p - 10) * $1 / n, h - p - (h - p - 10) * r / t}')
    printf '<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>\n' "${colours[$k]}" "$points"
    printf '<text x="%d" y="%d" fill="%s">%s</text>\n' $((P + 10)) $((30 + 16 * k)) "${colours[$k]}" \
      "$e: $(sed -n 1p "$out/configs/$e.yaml" | sed 's/.*only, //')"
    k=$((k + 1))
  done
  printf '<text x="%d" y="%d">validation roll error, 0 .. %s deg, against epoch (1 .. %s)</text>\n' $P $((H - 15)) $top "$EPOCHS"
  printf '</svg>\n'
} >"$out/roll_curves.svg"
step "wrote $out/index.md and $out/roll_curves.svg"
