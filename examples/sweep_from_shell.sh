#!/usr/bin/env bash
# sweep_from_shell.sh: a 2 x 2 grid of walks, beam width x EDF force limit, under the PD
# thrust controller; apps/sweep runs them in parallel (GNU parallel) and gathers one
# summary row per walk into OUT_DIR/sweep.csv.
#
#   examples/sweep_from_shell.sh [OUT_DIR [EXTRA hrom-walk ARGS...]]
#   e.g. examples/sweep_from_shell.sh out/sweep --duration 1
#
# hrom-walk is $HROM_WALK, else build/apps/hrom-walk of this clone, else the one on PATH.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-out/sweep_example}
extra=("${@:2}")

# Widths [m] x force limits [N]: 4 walks. The first key varies slowest.
"$repo/apps/sweep" --out "$out" --quiet -- terrain.width=0.05,0.10 thrusters.max_force=5,19.6 \
  -- --controller pd "${extra[@]}"

# sweep.csv: the swept keys, then every summary key of hrom-walk (docs/cli.md). Pick a few
# columns by name, so that new summary keys do not shift them.
awk -F, -v OFS='\t' '
  NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i }
  { print $col["terrain.width"], $col["thrusters.max_force"], $col["distance_m"], $col["fell"],
          $col["max_abs_roll_deg"] }' "$out/sweep.csv"
