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

# lib name -> resolved path, over all binaries.
declare -A path_of
for binary in "$@"; do
  while read -r lib path; do
    [ -n "$path" ] && path_of["$lib"]="$(readlink -f "$path")"
  done < <(ldd "$binary" | awk '/=>/ && $3 ~ /^\// {print $1, $3} !/=>/ && $1 ~ /^\// {print $1, $1}')
done

# One dpkg -S for all paths: "package[:arch]: /path".
declare -A owner_of
while IFS= read -r line; do
  pkg="${line%%: /*}"
  file="/${line#*: /}"
  owner_of["$file"]="${pkg%%:*}"
done < <(dpkg -S "${path_of[@]}" 2>/dev/null || true)
# Files dpkg knows under their /usr-merged name only.
for lib in "${!path_of[@]}"; do
  file="${path_of[$lib]}"
  if [ -z "${owner_of[$file]:-}" ]; then
    alt="$(dpkg -S "${file#/usr}" 2>/dev/null | head -n1 || true)"
    [ -n "$alt" ] && owner_of["$file"]="$(echo "${alt%%: /*}" | sed 's/:.*$//')"
  fi
done

status=0
for lib in "${!path_of[@]}"; do
  file="${path_of[$lib]}"
  owner="${owner_of[$file]:-}"
  if [ -z "$owner" ]; then
    echo "FAIL: $lib ($file) is owned by no Debian package"
    status=1
    continue
  fi
  if grep -qxF "$owner" <<<"$closure"; then continue; fi
  priority="$(dpkg-query -W -f='${Priority}' "$owner" 2>/dev/null || true)"
  case "$priority" in
    required | important) continue ;;
  esac
  echo "FAIL: $lib comes from package $owner (priority ${priority:-?}), which ./run deps does not install"
  status=1
done
echo "checked ${#path_of[@]} libraries of $# binaries against ${#declared[@]} declared packages"
exit "$status"
