#!/usr/bin/env bash
# test_results_args.sh REPO: scripts/results refuses bad arguments with exit 2 and a message
# naming the argument, before it runs anything, and leaves docs/results.md as it was.
# (A whole run takes tens of minutes: `scripts/results` itself is the way to check it.)
set -euo pipefail
repo=$1
script=$repo/scripts/results
fail() { echo "test_results_args: FAIL: $*" >&2; exit 1; }
[ -x /usr/bin/python3 ] || { echo "no /usr/bin/python3: skipped"; exit 77; }
page=$repo/docs/results.md
before=$(md5sum "$page" 2>/dev/null || true)

out=$("$script" --help) || fail "--help exited $?"
grep -q "(default docs/results.md)" <<<"$out" || fail "--help does not say what it writes"

source "$(dirname "${BASH_SOURCE[0]}")/expect_bad.sh"
expect_bad "unknown argument '--frobnicate'" --frobnicate
expect_bad "--jobs: '0' is not a positive whole number" --jobs 0
expect_bad "--jobs needs a value" --jobs
expect_bad "--build: no /nonexistent/hrom/apps/hrom-walk" --build /nonexistent/hrom
expect_bad "--out: the folder of '/nonexistent/dir/results.md' does not exist" --out /nonexistent/dir/results.md
expect_bad "--robustness-args: '--out' is set by results itself" --robustness-args "--seeds 2 --out /tmp/x"
expect_bad "--robustness-args: '--report-only' is set by results itself" --robustness-args "--report-only"
expect_bad "--robustness-args: ''--seeds' does not split" --robustness-args "'--seeds"

[ "$(md5sum "$page" 2>/dev/null || true)" = "$before" ] || fail "docs/results.md changed"
echo "test_results_args: 9 checks passed"
