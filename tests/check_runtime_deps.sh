#!/usr/bin/env bash
# Every shared library the given binaries load must come from a package that `./run deps`
# installs (or one of their dependencies), or from the base system (priority required or
# important). Otherwise a fresh machine that ran ./run deps could not run radcam.
#   check_runtime_deps.sh RUN_SCRIPT BINARY...
set -euo pipefail
run_script="$1"
shift

mapfile -t declared < <("$run_script" deps --list)
# The installed dependency closure of the declared packages.
closure="$(apt-cache depends --recurse --installed --no-recommends --no-suggests --no-conflicts \
  --no-breaks --no-replaces --no-enhances "${declared[@]}" 2>/dev/null |
  sed -n 's/^\([^ <][^ ]*\)$/\1/p; s/^ *\(Pre\)\{0,1\}Depends: \([^<][^ ]*\)$/\2/p' |
  sed 's/:.*$//' | sort -u)"

status=0
checked=0
for binary in "$@"; do
  while read -r lib path; do
    [ -n "$path" ] || continue
    real="$(readlink -f "$path")"
    owner="$(dpkg -S "$real" 2>/dev/null || dpkg -S "$path" 2>/dev/null || true)"
    owner="${owner%%:*}"
    checked=$((checked + 1))
    if [ -z "$owner" ]; then
      echo "FAIL: $(basename "$binary") loads $lib ($real), which no Debian package owns"
      status=1
      continue
    fi
    if grep -qxF "$owner" <<<"$closure"; then continue; fi
    priority="$(dpkg-query -W -f='${Priority}' "$owner" 2>/dev/null || true)"
    case "$priority" in
      required | important) continue ;;
    esac
    echo "FAIL: $(basename "$binary") loads $lib from package $owner (priority ${priority:-?}),"\
      "which ./run deps does not install"
    status=1
  done < <(ldd "$binary" | awk '/=>/ && $3 ~ /^\// {print $1, $3} !/=>/ && $1 ~ /^\// {print $1, $1}')
done
echo "checked $checked libraries of $# binaries against ${#declared[@]} declared packages"
exit "$status"
