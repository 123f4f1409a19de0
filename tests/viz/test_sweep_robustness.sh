#!/usr/bin/env bash
# test_sweep_robustness.sh APPS_DIR HROM_WALK WORK_DIR: what apps/sweep does to a folder
# that holds a complete sweep when the next one is bad, fails, is interrupted, overlaps
# another or is resumed. Exit 77 = skipped.
set -euo pipefail
apps=$1 exe=$2 work=$3
fail() { echo "test_sweep_robustness: FAIL: $*" >&2; exit 1; }
for t in parallel bzip2 flock sha256sum timeout; do
  command -v "$t" >/dev/null || { echo "test_sweep_robustness: SKIP: $t not installed"; exit 77; }
done
rm -rf "$work"; mkdir -p "$work"
export TMPDIR=$work/tmpdir; mkdir -p "$TMPDIR"  # the jobs' scratch folders must not survive
sweep=("$apps/sweep" --hrom-walk "$exe")  # an array: it runs under timeout and in the background

dir=$work/sweep
# A complete sweep in $dir; every case below must leave its three files byte-identical.
fast=(terrain.width=0.05,0.10 thrusters.max_force=5,19.6)
"${sweep[@]}" --out "$dir" --quiet -- "${fast[@]}" -- --controller pd --duration 0.2 || fail "the first sweep"
(cd "$dir" && sha256sum grid.tsv results.tsv sweep.csv) >"$work/before.sha256"
# runs_gone: no hrom-walk of this sweep folder is running, within 10 s. A run sent SIGTERM
# can still be exiting, holding the sweep's lock, just after the sweep itself has ended;
# 10 s is far less than the 30 s such a run would go on for if it were left running.
runs_gone() {
  timeout 10 bash -c 'while ps -eo args= | grep -F -- "$1/.sweep-work/" | grep -qv grep; do sleep 0.05; done' _ "$dir"
}
unchanged() {  # unchanged WHAT [ps]: the old files are as they were, nothing temporary is
  # left (in $TMPDIR, in $dir, in $dir/.sweep-work but the unfinished sweep's results);
  # with ps, no hrom-walk run of the sweep is left either.
  (cd "$dir" && sha256sum --quiet -c "$work/before.sha256") ||
    fail "$1: grid.tsv, results.tsv or sweep.csv changed"
  local f left=()
  for f in "$TMPDIR"/* "$TMPDIR"/.[!.]*; do [ -e "$f" ] && left+=("$f"); done
  for f in "$dir"/* "$dir"/.[!.]*; do
    case ${f##*/} in .sweep.lock|grid.tsv|results.tsv|sweep.csv|runs|.sweep-work|'*'|'.[!.]*') ;; *) left+=("$f") ;; esac
  done
  for f in "$dir"/.sweep-work/* "$dir"/.sweep-work/.[!.]*; do
    case ${f##*/} in fingerprint|program|results.tsv|runs|'*'|'.[!.]*') ;; *) left+=("$f") ;; esac
  done
  [ ${#left[@]} -eq 0 ] || fail "$1: left behind: ${left[*]}"
  if [ "${2:-}" = ps ]; then
    runs_gone || fail "$1: hrom-walk runs are left"
  fi
}
# expect CODE WHAT PATTERN... -- COMMAND: it exits CODE, its stderr holds each PATTERN (fixed
# strings), and it took at most 60 s (a guard against a hang, generous for a loaded machine).
expect() {
  local want=$1 what=$2 rc=0 patterns=(); shift 2
  while [ "$1" != -- ]; do patterns+=("$1"); shift; done; shift
  timeout 60 "$@" 2>"$work/stderr.txt" || rc=$?
  [ "$rc" = "$want" ] || fail "$what: exit code $rc, not $want: $(cat "$work/stderr.txt")"
  for p in "${patterns[@]}"; do
    grep -qF -- "$p" "$work/stderr.txt" || fail "$what: the message does not name '$p': $(cat "$work/stderr.txt")"
  done
}

# 1. Bad input is found by hrom-walk --check before any run, in well under a few seconds
# (the runs would take minutes): exit 2, hrom-walk's message, nothing created or replaced.
slow=(-- --controller pd --duration 200 --rate 10)
start=$(date +%s)
expect 2 "a misspelt key" "terrian.width" "did you mean 'terrain.width'" -- \
  "${sweep[@]}" --out "$dir" -- terrian.width=0.05,0.10 thrusters.max_force=5 "${slow[@]}"
unchanged "a misspelt key"
expect 2 "a bad value" "terrain.width" "-1" "thrusters.max_force=5" -- \
  "${sweep[@]}" --out "$dir" -- thrusters.max_force=5,19.6 terrain.width=0.05,0.10,-1 "${slow[@]}"
unchanged "a bad value"
expect 2 "a bad value of the second key only" "thrusters.max_force" "abc" -- \
  "${sweep[@]}" --out "$dir" -- terrain.width=0.05,0.10 thrusters.max_force=5,abc "${slow[@]}"
unchanged "a bad value of the second key"
expect 2 "a bad extra argument" "--controller" "fast" -- \
  "${sweep[@]}" --out "$dir" -- terrain.width=0.05 -- --controller fast
unchanged "a bad extra argument"
[ $(($(date +%s) - start)) -le 15 ] || fail "the checks took $(($(date +%s) - start)) s: were runs started?"
[ ! -e "$dir/.sweep-work" ] || fail "bad input created $dir/.sweep-work"

# A point that only fails in combination (each value is fine with the other key's first
# value) is found while running: the sweep halts with exit 2 and hrom-walk's message.
# (With a copy of hrom-walk, to "rebuild" it below.)
cp "$exe" "$work/hrom-walk"
combination=("$apps/sweep" --hrom-walk "$work/hrom-walk" --out "$dir" --jobs 1 --
  ground.mu_static=0.6,0.4 ground.mu_coulomb=0.3,0.5 -- --controller pd --duration 0.2)
expect 2 "a bad combination" "ground.mu_static" "0.4" "grid point 3" -- "${combination[@]}"
unchanged "a bad combination"
[ "$(cut -f1,2 "$dir/.sweep-work/results.tsv" | tr '\t\n' ': ')" = "0:0 1:0 2:0 3:2 " ] ||
  fail "a bad combination: the working results are not runs 0-2 walked, 3 bad input: $(cat "$dir/.sweep-work/results.tsv")"
# Run again, it reuses the 3 runs that walked and fails again; after hrom-walk changed
# (another time stamp), it reuses none.
expect 2 "a bad combination again" "reusing 3 of 4 runs" "grid point 3" -- "${combination[@]}"
unchanged "a bad combination again"
touch -d "1 hour ago" "$work/hrom-walk"
expect 2 "a bad combination, hrom-walk changed" "$work/hrom-walk has changed" "grid point 3" -- "${combination[@]}"
! grep -q reusing "$work/stderr.txt" || fail "runs of another hrom-walk were reused: $(cat "$work/stderr.txt")"
unchanged "a bad combination, hrom-walk changed"

# 2. An extra argument that sets a swept key: exit 2 naming the key and the argument.
refuse() {  # refuse KEY ARGUMENT-AS-SHOWN -- GRID... -- EXTRA...
  local key=$1 shown=$2; shift 3
  expect 2 "'$shown' with $key swept" "'$key'" "'$shown'" -- "${sweep[@]}" --out "$dir" -- "$@"
  unchanged "'$shown' with $key swept"
}
refuse terrain.width "--set terrain.width=0.2" -- terrain.width=0.05,0.10 -- --set terrain.width=0.2
refuse terrain.width "--set= terrain.width =0.2" -- terrain.width=0.05,0.10 -- --controller pd "--set= terrain.width =0.2"
refuse terrain.width "--set terrain={width: 0.2}" -- terrain.width=0.05 -- --set "terrain={width: 0.2}"
refuse sim.duration "--duration 1" -- sim.duration=0.1,0.2 -- --controller pd --duration 1
refuse sim.duration "--duration=1" -- sim.duration=0.1,0.2 -- --duration=1
refuse sim.output_rate "--rate 50" -- sim.output_rate=100 -- --rate 50
refuse sim.output_rate "--rate=50" -- gait.velocity=0.1 sim.output_rate=100 -- --rate=50
# Not a swept key: fine (the sweep runs).
"${sweep[@]}" --out "$work/other" --quiet -- terrain.width=0.05 -- --controller pd --duration 0.2 --set thrusters.max_force=10 ||
  fail "--set of a key that is not swept was refused"

# 4. One sweep per folder: while a sweep runs (a slow grid, one run at a time), a second
# sweep or --gather into the folder is refused at once; a --task-index run is not (array
# tasks run side by side). SIGTERM stops the sweep before any run is done: nothing changed.
results=$dir/.sweep-work/results.tsv
rm -r "$dir/.sweep-work"  # (the bad combination's)
"${sweep[@]}" --out "$dir" --jobs 1 -- terrain.width=0.10,0.11 -- --controller pd --duration 10000 --rate 1 2>"$work/locked.txt" &
pid=$!
timeout 90 bash -c 'until [ -n "$(ls -A "$1" 2>/dev/null)" ]; do sleep 0.05; done' _ "$dir/.sweep-work/tmp" ||
  { kill -TERM "$pid"; fail "the slow sweep started no run in 90 s: $(cat "$work/locked.txt")"; }
expect 2 "a second sweep" "another sweep is running in $dir" -- \
  "${sweep[@]}" --out "$dir" -- terrain.width=0.05 -- --controller pd --duration 0.2
expect 2 "a gather during a sweep" "another sweep is running in $dir" -- \
  "${sweep[@]}" --out "$dir" --gather -- terrain.width=0.10,0.11 -- --controller pd --duration 10000 --rate 1
timeout 60 "${sweep[@]}" --out "$dir" --quiet --task-index 0 -- terrain.width=0.05 -- --controller pd --duration 0.2 ||
  fail "--task-index into a folder with a sweep running"
rm -r "$dir/parts"
kill -0 "$pid" 2>/dev/null || fail "the slow sweep ended by itself: $(cat "$work/locked.txt")"
kill -TERM "$pid"; rc=0
timeout 60 bash -c 'while kill -0 "$1" 2>/dev/null; do sleep 0.05; done' _ "$pid" ||
  { kill -KILL "$pid"; fail "the slow sweep did not stop within 60 s of SIGTERM"; }
wait "$pid" || rc=$?
[ "$rc" = 143 ] || fail "the slow sweep: exit code $rc after SIGTERM, not 143: $(cat "$work/locked.txt")"
unchanged "the slow sweep stopped by SIGTERM" ps

# 5. A grid of 6 runs of some 0.3 s each, one at a time, interrupted once its first results
# are in: rc 128 + the signal, the old files unchanged, no scratch left, the finished runs
# kept; run again, it reuses them.
grid=(terrain.width=0.10,0.11,0.12 thrusters.max_force=10,19.6)
long=(-- --controller pd --duration 30 --rate 10)
# interrupt SIGNAL N [sweep options]: start the sweep in the background, send SIGNAL
# once N results are in, check its exit code and what it left.
interrupt() {
  local sig=$1 n=$2 code rc=0 pid; shift 2
  case $sig in TERM) code=143 ;; HUP) code=129 ;; INT) code=130 ;; esac
  "${sweep[@]}" --out "$dir" --jobs 1 "$@" -- "${grid[@]}" "${long[@]}" 2>"$work/interrupted.txt" &
  pid=$!
  timeout 90 bash -c 'until [ "$(cat "$1" 2>/dev/null | wc -l)" -ge "$2" ]; do sleep 0.02; done' _ "$results" "$n" ||
    { kill -TERM "$pid"; fail "$sig: no $n results after 90 s: $(cat "$work/interrupted.txt")"; }
  kill -"$sig" "$pid"
  timeout 60 bash -c 'while kill -0 "$1" 2>/dev/null; do sleep 0.05; done' _ "$pid" ||
    { kill -KILL "$pid"; fail "$sig: the sweep did not stop within 60 s"; }
  wait "$pid" || rc=$?
  [ "$rc" = "$code" ] || fail "$sig: exit code $rc, not $code: $(cat "$work/interrupted.txt")"
  grep -qF "interrupted by SIG$sig" "$work/interrupted.txt" || fail "$sig: no message: $(cat "$work/interrupted.txt")"
  unchanged "SIG$sig" ps
  [ -s "$results" ] || fail "$sig: the finished runs were not kept"
}
interrupt TERM 1 --keep-runs
first=$(wc -l <"$results")
# Resumed and interrupted again (SIGHUP this time): the first runs are reused.
interrupt HUP $((first + 1)) --keep-runs
grep -qE "reusing $first of 6 runs" "$work/interrupted.txt" ||
  fail "the resumed sweep did not reuse $first runs: $(cat "$work/interrupted.txt"); runs/: $(ls -A "$dir/.sweep-work/runs" | tr '\n' ' '); results: $(cut -f1,2 "$results" | tr '\t\n' ': ')"
done_=$(wc -l <"$results")
[ "$done_" -lt 6 ] || fail "all 6 runs were done before SIGHUP"
# Resumed to the end: reuses them, then replaces the three files; nothing else is left.
"${sweep[@]}" --out "$dir" --keep-runs -- "${grid[@]}" "${long[@]}" 2>"$work/resumed.txt" || fail "the resumed sweep: $(cat "$work/resumed.txt")"
reused=$(sed -n 's/.*reusing \([0-9]*\) of 6 runs.*/\1/p' "$work/resumed.txt")
[ -n "$reused" ] && [ "$reused" -ge "$done_" ] || fail "the resumed sweep reused '$reused' runs, not $done_: $(cat "$work/resumed.txt")"
[ "$(ls -A "$dir" | sort | tr '\n' ' ')" = ".sweep.lock grid.tsv results.tsv runs sweep.csv " ] ||
  fail "after the resumed sweep $dir holds: $(ls -A "$dir" | tr '\n' ' ')"
[ -z "$(ls -A "$TMPDIR")" ] || fail "after the resumed sweep: left in \$TMPDIR: $(ls -A "$TMPDIR")"
[ "$(($(wc -l <"$dir/sweep.csv") - 1))" = 6 ] || fail "the resumed sweep.csv has not 6 rows"
[ "$(ls -A "$dir/runs" | tr '\n' ' ')" = "0000.csv 0001.csv 0002.csv 0003.csv 0004.csv 0005.csv " ] ||
  fail "--keep-runs: the resumed sweep's runs/ holds $(ls -A "$dir/runs" | tr '\n' ' ')"
[ "$(cut -f1 "$dir/results.tsv" | tr '\n' ' ')" = "0 1 2 3 4 5 " ] || fail "results.tsv is not one line per point"
# The same rows as a sweep from scratch (--fresh), but for the wall times.
cols() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i }
  { print $c["terrain.width"], $c["thrusters.max_force"], $c["distance_m"], $c["max_abs_roll_deg"], $c["fell"], $c["run"] }' "$1"; }
cp "$dir/sweep.csv" "$work/resumed.csv"
(cd "$dir" && sha256sum grid.tsv results.tsv sweep.csv) >"$work/before.sha256"
# Another grid interrupted: the complete sweep stays; its working results are dropped by
# the next sweep of the first grid, run --fresh.
grid_b=(terrain.width=0.13,0.14,0.15 thrusters.max_force=10,19.6)
"${sweep[@]}" --out "$dir" --jobs 1 -- "${grid_b[@]}" "${long[@]}" 2>/dev/null & pid=$!
timeout 90 bash -c 'until [ -s "$1" ]; do sleep 0.05; done' _ "$results" || { kill -TERM "$pid"; fail "grid B: no result"; }
kill -TERM "$pid"; rc=0; wait "$pid" || rc=$?
[ "$rc" = 143 ] || fail "grid B: exit code $rc, not 143"
unchanged "grid B interrupted" ps
"${sweep[@]}" --out "$dir" --fresh -- "${grid[@]}" "${long[@]}" 2>"$work/fresh.txt" || fail "--fresh: $(cat "$work/fresh.txt")"
! grep -q "reusing" "$work/fresh.txt" || fail "--fresh reused runs: $(cat "$work/fresh.txt")"
[ "$(cols "$dir/sweep.csv")" = "$(cols "$work/resumed.csv")" ] || fail "the resumed sweep's rows differ from a fresh sweep's"
[ ! -e "$dir/.sweep-work" ] || fail "--fresh left $dir/.sweep-work"
# A different grid after an interrupted one: its runs are discarded, not reused.
"${sweep[@]}" --out "$dir" --jobs 1 -- "${grid_b[@]}" "${long[@]}" 2>/dev/null & pid=$!
timeout 90 bash -c 'until [ -s "$1" ]; do sleep 0.05; done' _ "$results" || { kill -TERM "$pid"; fail "grid B again: no result"; }
kill -TERM "$pid"; wait "$pid" || true
runs_gone || fail "grid B interrupted again: hrom-walk runs are left"
"${sweep[@]}" --out "$dir" -- terrain.width=0.05 thrusters.max_force=10,19.6 -- --controller pd --duration 0.2 2>"$work/other_grid.txt" ||
  fail "a third grid: $(cat "$work/other_grid.txt")"
grep -q "discarding the unfinished runs of another grid" "$work/other_grid.txt" || fail "no note on the discarded runs: $(cat "$work/other_grid.txt")"
! grep -q "reusing" "$work/other_grid.txt" || fail "another grid reused runs"
[ "$(($(wc -l <"$dir/sweep.csv") - 1))" = 2 ] || fail "the third grid's sweep.csv has not 2 rows"
[ "$(ls -A "$dir" | sort | tr '\n' ' ')" = ".sweep.lock grid.tsv results.tsv runs sweep.csv " ] ||
  fail "after the third grid $dir holds: $(ls -A "$dir" | tr '\n' ' ')"

# --task-index interrupted: no part, no temporary part, no scratch.
tasks=$work/tasks
"$apps/sweep" --out "$tasks" --hrom-walk "$exe" --task-index 1 --keep-runs -- "${grid[@]}" -- --controller pd --duration 5000 --rate 10 & pid=$!
timeout 60 bash -c 'until [ -n "$(ls -A "$1" 2>/dev/null)" ]; do sleep 0.05; done' _ "$TMPDIR" || fail "the task did not start"
kill -TERM "$pid"; rc=0; wait "$pid" || rc=$?
[ "$rc" = 143 ] || fail "--task-index interrupted: exit code $rc, not 143"
[ -z "$(ls -A "$tasks/parts")" ] || fail "--task-index interrupted left: $(ls -A "$tasks/parts")"
[ -z "$(ls -A "$tasks/runs")" ] || fail "--task-index interrupted left: $(ls -A "$tasks/runs")"
[ -z "$(ls -A "$TMPDIR")" ] || fail "--task-index interrupted left in \$TMPDIR: $(ls -A "$TMPDIR")"
echo "test_sweep_robustness: ok"
