#!/usr/bin/env bash
# The radcam CLI skeleton: help and version succeed; unknown subcommands and options are usage
# errors (exit 2) with a message that names the offending word.
set -u
radcam="$1"
failures=0
check() {  # check DESCRIPTION EXPECTED_RC PATTERN -- ARGS...
  local what="$1" want_rc="$2" pattern="$3"
  shift 4
  local out rc
  out="$("$radcam" "$@" 2>&1)"
  rc=$?
  if [ "$rc" -ne "$want_rc" ]; then
    echo "FAIL: $what: exit $rc, expected $want_rc; output:"; echo "$out"; failures=$((failures + 1))
  elif ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL: $what: output lacks /$pattern/:"; echo "$out"; failures=$((failures + 1))
  else
    echo "ok: $what"
  fi
}
check "--help" 0 "Usage: radcam" -- --help
check "no arguments shows help" 0 "Usage: radcam" --
check "--version" 0 "^radcam [0-9]+\.[0-9]+\.[0-9]+$" -- --version
check "unknown subcommand" 2 "frobnicate" -- frobnicate
check "unknown subcommand hints at --help" 2 "radcam --help" -- frobnicate
check "unknown option" 2 "--no-such-option" -- --no-such-option
[ "$failures" -eq 0 ]
