#!/usr/bin/env bash
# radcam demo --quick end to end (real SUMO, OSMesa and libtorch on a tiny plan): every step runs,
# index.md tables the four reports and every picture it links exists, the calibration of T1's
# station names its error against the truth, and a second run resumes instead of redoing work.
set -u
radcam="$1"
dir="$(mktemp -d /tmp/radcam_demo_test.XXXXXX)"
trap 'rm -rf "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

if ! "$radcam" demo --quick --out "$dir/demo" >"$dir/log1" 2>&1; then
  cat "$dir/log1"; echo "FAIL: radcam demo --quick exited non-zero"; exit 1
fi
index="$dir/demo/index.md"
[ -s "$index" ] || { cat "$dir/log1"; echo "FAIL: no index.md"; exit 1; }
for row in "T1 random" "T1 static" "T2 random" "T2 static"; do
  grep -qE "^\| \[$row\]\(reports/[^)]*/report.md\) \| (random|static) \| [0-9]+ \| " "$index" ||
    fail "index.md has no table row for $row"
done
# Every relative link and picture in the index points at a file.
links=0
while read -r target; do
  links=$((links + 1))
  [ -e "$dir/demo/$target" ] || fail "index.md links $target, which does not exist"
done < <(grep -oE '\]\([^)]+\)' "$index" | sed -E 's/^\]\(//; s/\)$//')
[ "$links" -ge 14 ] || fail "index.md has only $links links"
for pic in reports/T1-random/histograms.png reports/T1-static/static.png model/learning_curves.png; do
  head -c 8 "$dir/demo/$pic" | od -An -tx1 | grep -q '89 50 4e 47' || fail "$pic is not a PNG"
done
grep -qE '^error_corrected_deg: \{tilt: [0-9.e+-]+, pan: ' "$dir/demo/calibrate/T1-corrected.yaml" ||
  fail "the calibration has no error against the truth"
grep -qE '^trusted: (true|false)' "$index" || fail "the index does not say whether calibrate trusts its result"
grep -qE '^refinement_tilt_pan_roll_deg: \[' "$dir/demo/calibrate/T1-refined.yaml" ||
  fail "the refined calibration does not say what the refinement turned"
grep -qE '^refine_rms_px: \[' "$index" || fail "the index does not show the refined calibration"
grep -qE '^\| train the cascade' "$index" || fail "the first run's index lists no training step"
grep -q '^\[demo 1/' "$dir/log1" || fail "no step progress printed"

# A second run does nothing again: every step is done before, no frame is written, no training
# runs, and the index is still there.
if ! "$radcam" demo --quick --out "$dir/demo" >"$dir/log2" 2>&1; then
  cat "$dir/log2"; fail "the second run failed"
fi
[ "$(grep -cE '^\[demo [0-9]+/[0-9]+\] .*: done before$' "$dir/log2")" -eq 12 ] ||
  fail "the second run did not find all 12 steps done before"
grep -qE '^wrote [0-9]' "$dir/log2" && fail "the second run generated frames again"
grep -qE '^\| train the cascade .* \| done before \|$' "$index" ||
  fail "the second run's index does not say the training was done before"
grep -qE '^\| \[T1 random\]' "$index" || fail "the second run lost the index"
# A step whose output has gone runs again, and only that one.
rm -rf "$dir/demo/reports/T2-static"
"$radcam" demo --quick --out "$dir/demo" >"$dir/log3" 2>&1 || { cat "$dir/log3"; fail "the third run failed"; }
[ "$(grep -cE ': done before$' "$dir/log3")" -eq 11 ] || fail "the third run ran more than the missing step"
grep -q '^\[demo 9/12\] evaluate static protocol on T2$' "$dir/log3" || fail "the third run did not redo T2 static"
[ -f "$dir/demo/reports/T2-static/report.json" ] || fail "the third run did not make T2 static again"

[ "$failures" -eq 0 ] && echo "ok: radcam demo --quick" || exit 1
