#!/usr/bin/env bash
# test_speed_frontier.sh REPO HROM_WALK TMP: scripts/speed-frontier on 1.2 s walks (60
# intervals): bad options are exit 2 naming them; the scripted legs' min_time cells on two
# beams give a table with every column and a PNG; --rates sweeps legs.length_rate_max with
# the free legs (on a 5 mm beam, where the plan's tracking start fails fast, so each cell
# says "no plan"); and scripts/results's speed_table() pairs the two legs' sweeps cell by
# cell, saying "no plan" and "not run" where a sweep has no walk. docs/results.md is not
# touched.
set -euo pipefail
repo=$1 walk=$2 tmp=$3
script=$repo/scripts/speed-frontier
fail() { echo "test_speed_frontier: FAIL: $*" >&2; exit 1; }
[ -x /usr/bin/python3 ] || { echo "no /usr/bin/python3: skipped"; exit 77; }
/usr/bin/python3 -c "import matplotlib" 2>/dev/null || { echo "no matplotlib: skipped"; exit 77; }
command -v parallel >/dev/null || { echo "no GNU parallel: skipped"; exit 77; }
page=$repo/docs/results.md
before=$(md5sum "$page" 2>/dev/null || true)
rm -rf "$tmp" && mkdir -p "$tmp"
export HROM_WALK=$walk

source "$(dirname "${BASH_SOURCE[0]}")/expect_bad.sh"
expect_bad "--legs: 'bogus' is neither scripted nor free" --legs bogus --out "$tmp/bad"
expect_bad "--forces: '2,5' must be one value with --rates" --rates 1,2 --forces 2,5 --out "$tmp/bad"
expect_bad "unknown option '--frobnicate'" --frobnicate
[ ! -e "$tmp/bad" ] || fail "a refused call wrote $tmp/bad"

short=(--duration 1.2 --set ocp.intervals=60)
table=$("$script" --legs scripted --widths 0.03,0.10 --forces 19.6 --jobs 2 --out "$tmp/speed-frontier-scripted" \
  -- "${short[@]}" 2>/dev/null) || fail "the scripted frontier exited $?"
header=$(sed -n 1p <<<"$table")
for col in "t_f [s]" "avg speed [m/s]" "RMS attitude error [deg]" "peak EDF force [N]" "mean EDF force [N]" \
           "active constraints"; do
  grep -qF "$col" <<<"$header" || fail "no column '$col' in: $header"
done
[ "$(grep -c '^| 0\.' <<<"$table")" -eq 2 ] || fail "not one row per beam: $table"
grep -q '^| 0.03 | 19.6 | 1.08 | ' <<<"$table" || fail "the 0.03 m cell is not at t_f = 1.08 s: $table"
head -c 8 "$tmp/speed-frontier-scripted/speed.png" | od -c | grep -q "P   N   G" || fail "speed.png is not a PNG"

rates=$("$script" --rates 0.8,1 --widths 0.005 --forces 19.6 --jobs 2 --out "$tmp/rates" -- "${short[@]}" \
  2>/dev/null) || fail "the --rates frontier exited $?"
grep -qF '`legs.length_rate_max` [m/s]' <<<"$rates" || fail "--rates: no rate column: $rates"
[ "$(grep -c '^| 0.005 | 0.8 | no plan\|^| 0.005 | 1 | no plan' <<<"$rates")" -eq 2 ] || fail "--rates rows: $rates"
[ -s "$tmp/rates/speed.png" ] || fail "--rates drew no figure"

# The free legs' sweep, made from the scripted one: its 0.03 m cell without a plan, its
# 0.10 m cell not run.
mkdir -p "$tmp/speed-frontier-free"
/usr/bin/python3 - "$tmp" "$repo" <<'PY' || fail "speed_table's checks failed"
import csv, importlib.machinery, importlib.util, os, re, sys
tmp, repo = sys.argv[1:]
with open(os.path.join(tmp, "speed-frontier-scripted", "sweep.csv"), newline="") as f:
    rows = list(csv.DictReader(f))
free = [dict(rows[0], exit_code="4", solve_count="4", solve_status="Maximum_Iterations_Exceeded",
             solve_iterations="1000")]
with open(os.path.join(tmp, "speed-frontier-free", "sweep.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(free)
loader = importlib.machinery.SourceFileLoader("results", os.path.join(repo, "scripts", "results"))
spec = importlib.util.spec_from_loader("results", loader)
results = importlib.util.module_from_spec(spec)
loader.exec_module(results)
table = results.speed_table(tmp).splitlines()
def check(ok, what):
    if not ok:
        sys.exit("test_speed_frontier: FAIL: %s\n%s" % (what, "\n".join(table)))
check(len(table) == 6, "a header, a separator and two rows per cell")
check("`ocp.legs`" in table[0] and "mean EDF force [N]" in table[0], "the header")
check(table[2].startswith("| 0.03 | 19.6 | `scripted` | 1.08 |"), "the scripted 0.03 m row")
check(table[3].startswith("| 0.03 | 19.6 | `free` | no plan (Maximum_Iterations_Exceeded after 1000 iterations) |"),
      "the free 0.03 m row says no plan")
check(table[5].startswith("| 0.10 | 19.6 | `free` | not run |"), "the free 0.10 m row says not run")
cells = lambda line: len(re.findall(r"(?<!\\)\|", line))  # markdown's cell bars, not \|
check(all(cells(line) == cells(table[0]) for line in table), "every row has the header's columns")
figure = results.speed_frontier_figure(tmp)
with open(figure, "rb") as f:
    check(f.read(8) == b"\x89PNG\r\n\x1a\n", "the side-by-side figure is a PNG")
PY
[ "$(md5sum "$page" 2>/dev/null || true)" = "$before" ] || fail "docs/results.md changed"
rm -rf "$tmp"
echo "test_speed_frontier: passed"
