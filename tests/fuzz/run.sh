#!/usr/bin/env bash
# Build the config-parser fuzzers (libFuzzer + ASan + UBSan, clang++) and run each for
# SECONDS (default 60) from the seed corpus in tests/fuzz/corpus/. Fails on any finding:
# a crash, an exception other than hrom::ConfigError, a leak, a sanitizer report, a
# timeout or running out of memory. The reproducer is left in $FUZZ_BUILD/fuzz/artifacts/
# and its path printed.
#
#   tests/fuzz/run.sh [SECONDS]          build and run both targets
#   FUZZ_BUILD=build-sanitize tests/fuzz/run.sh 5
#                                        use (and reconfigure) another CMake build folder
#   tests/fuzz/run.sh --build-only       only build (e.g. to reproduce a finding:
#                                        build-fuzz/tests/fuzz/fuzz_config build-fuzz/fuzz/artifacts/config-crash-...)
#
# The targets are CMake targets of a build with HROM_FUZZ=ON (tests/fuzz/CMakeLists.txt),
# linked against the library of that build. FUZZ_BUILD (default build-fuzz) is created
# with clang++ and the sanitizers when it does not exist; an existing folder must be a
# clang++ build with HROM_SANITIZE=ON, and gets HROM_FUZZ=ON (CI passes its sanitizer
# build, which then rebuilds nothing). New inputs a run finds go to
# $FUZZ_BUILD/fuzz/corpus/<target>/, not into the repository's seed corpus.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
seconds=60
build_only=0
case "${1:-}" in
  --build-only) build_only=1 ;;
  "") ;;
  *[!0-9]* | 0) echo "usage: tests/fuzz/run.sh [SECONDS > 0 | --build-only]" >&2; exit 2 ;;
  *) seconds=$1 ;;
esac
out=${FUZZ_BUILD:-$root/build-fuzz}
CXX=${FUZZ_CXX:-clang++}

# clang and its libFuzzer runtime (Debian: clang, libclang-rt-14-dev) when missing.
have_fuzzer() {
  command -v "$CXX" >/dev/null && echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
    "$CXX" -x c++ -fsanitize=fuzzer,address,undefined -o /dev/null - 2>/dev/null
}
if ! have_fuzzer; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "fuzz: $CXX with -fsanitize=fuzzer is missing; install clang and libclang-rt-14-dev" >&2
    exit 1
  fi
  echo "fuzz: installing clang and libclang-rt-14-dev" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >/dev/null
  have_fuzzer || { echo "fuzz: $CXX still cannot build a libFuzzer target" >&2; exit 1; }
fi

# ---- build ------------------------------------------------------------------
if [ -f "$out/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$out" -DHROM_FUZZ=ON >/dev/null
else
  # The sanitizer build of .ci/run, with the fuzzers (only they are built here).
  cmake -S "$root" -B "$out" $(command -v ninja >/dev/null && echo -G Ninja) -DCMAKE_CXX_COMPILER="$CXX" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DHROM_SANITIZE=ON -DHROM_FUZZ=ON -DHROM_BUILD_BENCHMARKS=OFF >/dev/null
fi
echo "== fuzz: building fuzz_config and fuzz_overrides in $out"
cmake --build "$out" -j"$(nproc 2>/dev/null || echo 2)" --target fuzz_config fuzz_overrides
bin=$out/tests/fuzz
mkdir -p "$out/fuzz/artifacts"
[ $build_only -eq 1 ] && { echo "fuzz: built $bin/fuzz_config $bin/fuzz_overrides"; exit 0; }

# ---- run --------------------------------------------------------------------
export HROM_FUZZ_CONFIG=$root/config/husky_carbon.yaml
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for t in config overrides; do
  work="$out/fuzz/corpus/$t"
  mkdir -p "$work"
  log="$out/fuzz/fuzz_$t.log"
  echo "== fuzz: fuzz_$t for $seconds s (log $log)"
  rc=0
  "$bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 -detect_leaks=1 \
    -print_final_stats=1 -dict=tests/fuzz/yaml.dict -artifact_prefix="$out/fuzz/artifacts/$t-" \
    "$work" "tests/fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
  if [ $rc -ne 0 ]; then
    status=1
    echo "fuzz: fuzz_$t FAILED (exit $rc) after ${runs:-?} runs; the report:" >&2
    grep -E -A40 '^==[0-9]+==|runtime error|deadly signal|uncaught exception|Test unit written' "$log" | head -80 >&2 || tail -40 "$log" >&2
    ls -1 "$out/fuzz/artifacts/$t-"* 2>/dev/null | sed 's/^/fuzz: reproducer: /' >&2 || true
  else
    echo "fuzz: fuzz_$t clean: ${runs:-?} runs in $seconds s, $cov, corpus $(ls "$work" | wc -l) + $(ls "tests/fuzz/corpus/$t" | wc -l) seeds"
  fi
done
exit $status
