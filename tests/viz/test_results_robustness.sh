#!/usr/bin/env bash
# test_results_robustness.sh REPO HROM_WALK TMP: the robustness step of scripts/results on a
# tiny grid (pd and mpc, one push, one beam, one seed, 1.2 s walks): it hands --jobs and
# --robustness-args to scripts/robustness, and returns the study's note, its table (a
# header, the separator and one row per push and beam) and its figure, a PNG. The step is
# called alone (the whole script takes about an hour); docs/results.md is not touched.
set -euo pipefail
repo=$1 walk=$2 tmp=$3
fail() { echo "test_results_robustness: FAIL: $*" >&2; exit 1; }
[ -x /usr/bin/python3 ] || { echo "no /usr/bin/python3: skipped"; exit 77; }
/usr/bin/python3 -c "import matplotlib" 2>/dev/null || { echo "no matplotlib: skipped"; exit 77; }
page=$repo/docs/results.md
before=$(md5sum "$page" 2>/dev/null || true)
rm -rf "$tmp" && mkdir -p "$tmp"
build=$(cd "$(dirname "$walk")/.." && pwd)
/usr/bin/python3 - "$repo" "$build" "$walk" "$tmp" <<'PY' || fail "the step's checks failed"
import importlib.machinery, importlib.util, os, sys
repo, build, walk, tmp = sys.argv[1:]
loader = importlib.machinery.SourceFileLoader("results", os.path.join(repo, "scripts", "results"))
spec = importlib.util.spec_from_loader("results", loader)
results = importlib.util.module_from_spec(spec)
loader.exec_module(results)
opts = results.parse_args(["--build", build, "--jobs", "1", "--robustness-args",
                           "--controllers pd,mpc --pushes 2 --widths 0.10 --seeds 1 -- --duration 1.2"])
note, table, figure = results.robustness(tmp, dict(os.environ, HROM_WALK=walk), ["--jobs", opts["jobs"]],
                                         opts["robustness"])
def check(ok, what):
    if not ok:
        sys.exit(f"test_results_robustness: FAIL: {what}\nnote: {note}\ntable:\n{table}")
check(note.startswith("Lateral push") and "1 seeds per cell" in note, "the note names the study and its seeds")
rows = table.splitlines()
check(len(rows) == 3, "a header, a separator and one row")
check("`pd` survived" in rows[0] and "`mpc` survived" in rows[0] and "`mpc` >= `pd`" in rows[0], "the header")
check(rows[2].startswith("| 2 | 0.10 | 1/1 (100 %) | 1/1 (100 %) | yes |"), "the row: both walk 1.2 s after a 2 N push")
check(figure == os.path.join(tmp, "robustness", "robustness.png"), "the figure's path")
with open(figure, "rb") as f:
    check(f.read(8) == b"\x89PNG\r\n\x1a\n", "the figure is a PNG")
print("test_results_robustness: the step's note, table and figure checked")
PY
[ "$(md5sum "$page" 2>/dev/null || true)" = "$before" ] || fail "docs/results.md changed"
rm -rf "$tmp"
