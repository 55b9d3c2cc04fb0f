#!/usr/bin/env bash
# ./run fuzz itself: a run whose target finds a bug exits 1 and prints the input's path and the
# first line of its report; the same target without its planted bug exits 0, and the earlier
# run's findings do not count against it (fuzz/selftest_fuzzer.cc).
#   run_fuzz_test.sh SOURCE_DIR          (exit 77: skipped, with the reason)
set -uo pipefail
src="$(realpath "$1")"
skip() { echo "SKIPPED: $*"; exit 77; }
command -v clang++ >/dev/null || skip "no clang++: ./run deps --fuzz installs it"
clang++ -print-file-name=libclang_rt.fuzzer-x86_64.a 2>/dev/null | grep -q / &&
  [ -f "$(clang++ -print-file-name=libclang_rt.fuzzer-x86_64.a)" ] ||
  skip "no libFuzzer runtime: ./run deps --fuzz installs libclang-rt-14-dev"
work="$(mktemp -d /tmp/radcam_fuzz_script_test.XXXXXX)"
trap 'rm -rf "$work"' EXIT
export RADCAM_BUILD_DIR="$work/build" RADCAM_FUZZ_OUT="$work/out"
fail() { echo "FAILED: $*"; exit 1; }

RADCAM_FUZZ_SELFTEST_BUG=1 "$src/run" fuzz 3 selftest >"$work/bug.log" 2>&1
rc=$?
cat "$work/bug.log"
[ "$rc" -eq 1 ] || fail "a run with a finding exited $rc, not 1"
grep -qE "FINDING $work/out/selftest/crash-[0-9a-f]+" "$work/bug.log" ||
  fail "the finding's input path is not printed"
grep -qE 'ERROR: AddressSanitizer: (heap|container)-buffer-overflow' "$work/bug.log" ||
  fail "the first line of the finding's report is not printed"
grep -qE 'selftest .* findings [1-9]' "$work/bug.log" || fail "the summary line counts no finding"

"$src/run" fuzz 2 selftest >"$work/clean.log" 2>&1
rc=$?
cat "$work/clean.log"
[ "$rc" -eq 0 ] || fail "a clean run after a run with findings exited $rc, not 0"
grep -q FINDING "$work/clean.log" && fail "a clean run printed an earlier run's finding"
grep -qE 'selftest .* findings 0' "$work/clean.log" || fail "the clean run's summary is missing"
echo "PASSED"
