#!/usr/bin/env bash
# check_layers.sh ROOT EXCEPTIONS: every `#include "hrom/<layer>/..."` in ROOT/include/hrom/<L>/
# and ROOT/src/<L>/ names a layer below L in the order that ROOT/docs/development.md states
# on its line `Layer order: a, b, c = d, ...` (lowest first; layers joined by `=` stand
# side by side and include neither the other). EXCEPTIONS lists, one per line, the
# upward includes not yet removed as `<file> -> <layer>` (# starts a comment): each must
# still occur, so the list can only shrink. Prints every violation; exit 1 if any.
set -euo pipefail
root=$1 exceptions=$2
order_line=$(grep -m1 '^Layer order: ' "$root/docs/development.md" || true)
if [ -z "$order_line" ]; then
  echo "check_layers: no 'Layer order: ' line in $root/docs/development.md" >&2
  exit 1
fi
declare -A rank
r=0
IFS=',' read -ra groups <<< "${order_line#Layer order: }"
for g in "${groups[@]}"; do
  IFS='=' read -ra names <<< "$g"
  for n in "${names[@]}"; do
    n=$(echo "$n" | tr -d ' `.')
    rank[$n]=$r
  done
  r=$((r + 1))
done
declare -A allowed used
while IFS= read -r line; do
  line=${line%%#*}
  line=$(echo "$line" | sed 's/  */ /g; s/^ //; s/ $//')
  [ -n "$line" ] && allowed[$line]=1
done < "$exceptions"
status=0
while IFS= read -r f; do
  rel=${f#"$root"/}
  layer=$(echo "$rel" | sed -E 's#^(include/hrom|src)/([a-z_]+)/.*#\2#')
  if [ -z "${rank[$layer]+x}" ]; then
    echo "check_layers: $rel is in folder '$layer', which the layer order does not name" >&2
    status=1
    continue
  fi
  for dep in $(grep -ho '#include "hrom/[a-z_]*/' "$f" | sed 's#.*"hrom/##; s#/$##' | sort -u); do
    [ "$dep" = "$layer" ] && continue
    if [ -z "${rank[$dep]+x}" ] || [ "${rank[$dep]}" -ge "${rank[$layer]}" ]; then
      key="$rel -> $dep"
      if [ -n "${allowed[$key]+x}" ]; then
        used[$key]=1
      else
        echo "check_layers: $key: layer '$layer' includes '$dep', which is not below it" >&2
        status=1
      fi
    fi
  done
done < <(find "$root/include/hrom" "$root/src" -mindepth 1 -type f \( -name '*.hpp' -o -name '*.cpp' \) \
         -path '*/*/*' | grep -E "^$root/(include/hrom|src)/[a-z_]+/" | sort)
# (An empty array is "unbound" to bash 5.1 under set -u: hence the ${...+...} guard.)
for key in ${allowed[@]+"${!allowed[@]}"}; do
  if [ -z "${used[$key]+x}" ]; then
    echo "check_layers: '$key' is listed in $exceptions but no longer occurs: remove it from the list" >&2
    status=1
  fi
done
n_allowed=0
[ -n "${allowed[*]+x}" ] && n_allowed=${#allowed[@]}
[ $status -eq 0 ] && echo "check_layers: ${#rank[@]} layers, $n_allowed listed exceptions, no other upward include"
exit $status
