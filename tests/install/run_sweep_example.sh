#!/usr/bin/env bash
# run_sweep_example.sh SCRIPT HROM_WALK WORK_DIR: examples/sweep_from_shell.sh with the
# installed hrom-walk, 0.3 s walks; 4 rows with the swept values. Exit 77 = skipped.
set -euo pipefail
script=$1 exe=$2 work=$3
fail() { echo "run_sweep_example: FAIL: $*" >&2; exit 1; }
for tool in parallel bzip2; do
  command -v "$tool" >/dev/null || { echo "run_sweep_example: SKIP: $tool not installed (scripts/install-deps)"; exit 77; }
done
rm -rf "$work"; mkdir -p "$work"
out=$(HROM_WALK=$exe bash "$script" "$work/sweep" --duration 0.3) || fail "the example exited with $?"
echo "$out"
[ "$(wc -l <<<"$out")" = 5 ] || fail "not a header and 4 rows"
[ "$(head -1 <<<"$out")" = $'terrain.width\tthrusters.max_force\tdistance_m\tfell\tmax_abs_roll_deg' ] ||
  fail "unexpected header: $(head -1 <<<"$out")"
for want in $'0.05\t5\t' $'0.05\t19.6\t' $'0.10\t5\t' $'0.10\t19.6\t'; do
  grep -q "^$want" <<<"$out" || fail "no row starting with $want"
done
echo "run_sweep_example: ok"
