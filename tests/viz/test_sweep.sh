#!/usr/bin/env bash
# test_sweep.sh APPS_DIR HROM_WALK WORK_DIR: apps/sweep on a 2x2 grid. Exit 77 = skipped.
set -euo pipefail
apps=$1 exe=$2 work=$3
fail() { echo "test_sweep: FAIL: $*" >&2; exit 1; }
command -v parallel >/dev/null || { echo "test_sweep: SKIP: GNU parallel not installed (apt-get install parallel)"; exit 77; }
rm -rf "$work"; mkdir -p "$work"
grid=(terrain.width=0.05,0.10 thrusters.max_force=5,19.6)

[ "$("$apps/sweep" --count -- "${grid[@]}")" = 4 ] || fail "--count is not 4"
[ "$("$apps/sweep" --list -- "${grid[@]}" | wc -l)" = 4 ] || fail "--list does not print 4 points"

# The sweep itself (stderr is not a terminal here: no progress output expected). Under
# pd: the rows are compared with the --task-index runs' below, and an mpc walk is only
# reproducible while no solve reaches its CPU-time limit (a sanitizer build's can).
"$apps/sweep" --out "$work/sweep" --hrom-walk "$exe" --jobs 2 --keep-runs -- "${grid[@]}" -- --duration 0.3 --controller pd \
  2>"$work/stderr.txt" || { cat "$work/stderr.txt" >&2; fail "apps/sweep exited with $?"; }
csv=$work/sweep/sweep.csv
[ -s "$csv" ] || fail "no $csv"
cat "$csv"
rows=$(($(wc -l <"$csv") - 1))
[ "$rows" = 4 ] || fail "sweep.csv has $rows data rows, not 4"
header=$(head -1 "$csv")
[[ "$header" == terrain.width,thrusters.max_force,controller,* ]] || fail "swept keys are not the first columns: $header"
for col in distance_m fell max_abs_roll_deg exit_code; do
  [[ ",$header," == *",$col,"* ]] || fail "no column $col in: $header"
done
for want in "0.05,5," "0.05,19.6," "0.10,5," "0.10,19.6,"; do
  grep -q "^$want" "$csv" || fail "no row starting with $want"
done
! grep -q $'\r' "$work/stderr.txt" || fail "progress output although stderr is not a terminal"
[ "$(ls "$work/sweep/runs" | wc -l)" = 4 ] || fail "--keep-runs: not 4 run CSVs in runs/"

# On a terminal (script(1) gives the sweep one) it shows progress; with --quiet it does not.
if command -v script >/dev/null; then
  cmd="'$apps/sweep' --out '$work/tty' --hrom-walk '$exe' -- gait.velocity=0.05,0.1 -- --duration 0.2"
  script -qec "$cmd" /dev/null >"$work/tty.txt" 2>&1 || fail "sweep on a terminal: $(cat "$work/tty.txt")"
  grep -q "2/2 runs done, .* s elapsed, ~.* s remaining" "$work/tty.txt" || fail "no progress on a terminal: $(cat "$work/tty.txt")"
  script -qec "'$apps/sweep' --quiet --out '$work/tty' --hrom-walk '$exe' -- gait.velocity=0.05 -- --duration 0.2" /dev/null >"$work/tty_quiet.txt" 2>&1 || fail "sweep --quiet on a terminal"
  [ ! -s "$work/tty_quiet.txt" ] || fail "--quiet on a terminal printed: $(cat "$work/tty_quiet.txt")"
fi

# A bad value fails the sweep with exit code 2 and hrom-walk's message.
rc=0
"$apps/sweep" --out "$work/bad" --hrom-walk "$exe" -- terrain.width=-1 -- --duration 0.3 2>"$work/bad.txt" || rc=$?
[ "$rc" = 2 ] || fail "bad input: exit code $rc, not 2"
grep -q "terrain.width" "$work/bad.txt" || fail "bad input: message does not name the key: $(cat "$work/bad.txt")"

# Without bzip2 (a minimal Debian lacks it; GNU parallel's --env needs it) the sweep stops
# at once with exit 2 and names it, before it creates anything. PATH: every program of
# this machine's but bzip2.
nobz=$work/path-without-bzip2; mkdir -p "$nobz"
for d in /usr/local/bin /usr/bin /bin; do
  for f in "$d"/*; do
    b=${f##*/}
    [ "$b" = bzip2 ] || [ -e "$nobz/$b" ] || [ ! -x "$f" ] || ln -s "$f" "$nobz/$b"
  done
done
rc=0
PATH=$nobz "$apps/sweep" --out "$work/nobz" --hrom-walk "$exe" -- "${grid[@]}" -- --controller pd 2>"$work/nobz.txt" || rc=$?
[ "$rc" = 2 ] || fail "without bzip2: exit code $rc, not 2: $(cat "$work/nobz.txt")"
grep -q "bzip2 not found" "$work/nobz.txt" || fail "without bzip2: message does not name it: $(cat "$work/nobz.txt")"
[ ! -e "$work/nobz" ] || fail "without bzip2: the sweep created its --out folder"

# Slurm-array style: one --task-index per point, then --gather; same rows.
for i in 0 1 2 3; do
  "$apps/sweep" --out "$work/tasks" --hrom-walk "$exe" --task-index "$i" -- "${grid[@]}" -- --duration 0.3 --controller pd
done
"$apps/sweep" --out "$work/tasks" --gather --quiet -- "${grid[@]}"
[ "$(cut -d, -f1,2,5 "$work/tasks/sweep.csv")" = "$(cut -d, -f1,2,5 "$csv")" ] ||
  fail "--task-index/--gather rows differ from the parallel sweep"
echo "test_sweep: ok"
