#!/usr/bin/env bash
# bench/accuracy/curves.sh MODEL OUT.svg [FREEZE]: the learning curves of a trained cascade as a
# picture.
# One panel per stage (MODEL/coarse/log.csv, MODEL/fine/log.csv, and MODEL/fine2/log.csv ... of a
# model with fine_stages > 1; their dashed lines are the paper's fine stage): validation mean absolute error
# of tilt, pan, roll and the total angle against epoch, the paper's T1 figures of that stage as
# dashed lines, the learning rate under each epoch where it changed, and a grey line after epoch
# FREEZE where the RGB stream was frozen (freeze_rgb_after_epochs; none when 0 or not given; a
# list such as 6,6,2 gives each stage its own, the last one serving the stages after it).
# Plain SVG from the logs, no plotting library.
set -euo pipefail
model="$1" svg="$2" freeze="${3:-0}"
stages=(coarse fine)
for stage in coarse fine; do
  [ -f "$model/$stage/log.csv" ] || { echo "curves.sh: no $model/$stage/log.csv" >&2; exit 1; }
done
for k in 2 3; do [ -f "$model/fine$k/log.csv" ] && stages+=("fine$k"); done
logs=()
for stage in "${stages[@]}"; do logs+=("$model/$stage/log.csv"); done
tmp="$svg.tmp"
awk -F, -v freeze="$freeze" -v names="${stages[*]}" '
  FNR == 1 { stage++; next }
  { n[stage]++; e = n[stage]; lr[stage, e] = $8
    for (k = 1; k <= 4; ++k) v[stage, e, k] = $(3 + k)
    if (e > max_e) max_e = e }
  END {
    panels = split(names, stage_name, " ")
    nfz = split(freeze, fz, ",")
    half = 450; W = half * panels; H = 340; P = 45; top = 5
    split("tilt pan roll total", name, " ")
    split("#1f77b4 #ff7f0e #2ca02c #000000", colour, " ")
    # The paper T1 figures per stage (docs/method.md): coarse 0.46 / 0.81 / 2.43 / 2.78, fine 0.21 / 0.32 / 1.32 / 1.45.
    split("0.46 0.81 2.43 2.78", paper1, " "); split("0.21 0.32 1.32 1.45", paper2, " ")
    printf "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" font-family=\"sans-serif\" font-size=\"12\">\n", W, H
    printf "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
    for (s = 1; s <= panels; ++s) {
      x0 = (s - 1) * half; w = half - P - 10; h = H - P - 20
      printf "<rect x=\"%d\" y=\"20\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"black\"/>\n", x0 + P, w, h
      printf "<text x=\"%d\" y=\"14\">%s stage: validation error, degrees, against epoch (1 .. %d)</text>\n", x0 + P, stage_name[s], max_e
      for (t = 0; t <= top; ++t)
        printf "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%d</text>\n", x0 + P - 6, 20 + h - h * t / top + 4, t
      for (k = 1; k <= 4; ++k) {
        ref = s == 1 ? paper1[k] : paper2[k]
        y = 20 + h - h * ref / top
        printf "<line x1=\"%d\" x2=\"%d\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-dasharray=\"4 3\" stroke-opacity=\"0.6\"/>\n", x0 + P, x0 + P + w, y, y, colour[k]
        pts = ""
        for (e = 1; e <= n[s]; ++e) {
          r = v[s, e, k] > top ? top : v[s, e, k]
          pts = pts sprintf("%.1f,%.1f ", x0 + P + w * e / max_e, 20 + h - h * r / top)
        }
        printf "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\" points=\"%s\"/>\n", colour[k], pts
        if (n[s] > 0)
          printf "<text x=\"%d\" y=\"%d\" fill=\"%s\">%s %.2f (last)</text>\n", x0 + P + w - 110, 38 + 15 * (k - 1), colour[k], name[k], v[s, n[s], k]
      }
      step = max_e > 50 ? 10 : 5
      for (e = step; e <= max_e; e += step)
        printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%d</text>\n", x0 + P + w * e / max_e, 20 + h + 14, e
      f = s <= nfz ? fz[s] : fz[nfz]
      if (f > 0 && f < n[s]) {
        x = x0 + P + w * (f + 0.5) / max_e
        printf "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"20\" y2=\"%d\" stroke=\"grey\"/>\n", x, x, 20 + h
        printf "<text x=\"%.1f\" y=\"%d\" fill=\"grey\">RGB frozen</text>\n", x + 4, 20 + h / 4
      }
      for (e = 2; e <= n[s]; ++e)
        if (lr[s, e] != lr[s, e - 1])
          printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\" fill=\"grey\">lr %g</text>\n", x0 + P + w * e / max_e, H - 8 - 12 * (e % 2), lr[s, e]
    }
    printf "<text x=\"%d\" y=\"%d\" fill=\"grey\">dashed: the paper, T1</text>\n", P + 6, H - P - 6
    printf "</svg>\n"
  }' "${logs[@]}" >"$tmp"
mv "$tmp" "$svg"
