#!/usr/bin/env bash
# bench/generate/side_by_side.sh: `radcam generate` end to end (start-up included: netconvert,
# SUMO's warm-up, the GL context) with two builds on one machine, in alternation, so that both
# see the same machine; the generation-speed issue's "before and after in one run". Per case:
# the best of ROUNDS runs, in frames/s, and the CPU time over the wall time (200 %: both cores
# busy); then whether both builds wrote the same files (every file's SHA-256).
#
#   bench/generate/side_by_side.sh BASE_RADCAM NEW_RADCAM [FRAMES (200)] [ROUNDS (2)]
#
# BASE_RADCAM: e.g. main's build in a second folder (git worktree add ../base main; build there),
# or a copy of build/radcam taken before a change.
set -euo pipefail
base="$(realpath "$1")" new="$(realpath "$2")" frames="${3:-200}" rounds="${4:-2}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cases=("a9-gantry 240 150" "a9-gantry 480 300" "a9-gantry 1920 1200" "ego-nuscenes 1600 900")
printf '%-24s | %21s | %21s | %6s | %s\n' "scenario, size" "base fps (CPU)" "new fps (CPU)" \
  "speed" "same files"
for c in "${cases[@]}"; do
  read -r scenario w h <<<"$c"
  declare -A best=() cpu=()
  for ((r = 0; r < rounds; r++)); do
    for which in base new; do
      bin="$base"
      [ "$which" = new ] && bin="$new"
      out="$work/$which"
      rm -rf "$out"
      TIMEFORMAT='%R %U %S'
      t="$({ time "$bin" generate --scenario "$scenario" --out "$out" --seed 1 \
        --set sampling.episodes=1 --set "sampling.frames_per_episode=$frames" \
        --set "sampling.image_width_px=$w" --set "sampling.image_height_px=$h" \
        >/dev/null 2>&1; } 2>&1)"
      read -r wall user sys <<<"$t"
      if [ -z "${best[$which]:-}" ] || awk "BEGIN{exit !($wall < ${best[$which]})}"; then
        best[$which]="$wall"
        cpu[$which]="$(awk "BEGIN{printf \"%.0f\", 100 * ($user + $sys) / $wall}")"
      fi
    done
  done
  same=yes
  (cd "$work/base" && find . -type f | sort | xargs sha256sum) >"$work/base.sha"
  (cd "$work/new" && find . -type f | sort | xargs sha256sum) >"$work/new.sha"
  cmp -s "$work/base.sha" "$work/new.sha" ||
    same="no: $(diff "$work/base.sha" "$work/new.sha" | grep -c '^>') of $(wc -l <"$work/new.sha") files differ"
  fb="$(awk "BEGIN{printf \"%.1f\", $frames / ${best[base]}}")"
  fn="$(awk "BEGIN{printf \"%.1f\", $frames / ${best[new]}}")"
  printf '%-24s | %12s fps (%3s %%) | %12s fps (%3s %%) | %5.2fx | %s\n' "$scenario ${w}x$h" \
    "$fb" "${cpu[base]}" "$fn" "${cpu[new]}" "$(awk "BEGIN{print ${best[base]} / ${best[new]}}")" \
    "$same"
done
