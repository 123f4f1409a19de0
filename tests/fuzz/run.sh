#!/usr/bin/env bash
# Build the config-parser fuzzers with clang++ (libFuzzer + ASan + UBSan) and run each
# for SECONDS (default 60) from the seed corpus in tests/fuzz/corpus/. Fails on any
# finding: a crash, an exception other than hrom::ConfigError, a leak, a sanitizer
# report, a timeout or running out of memory. The reproducer is left in
# $FUZZ_DIR/artifacts/ (default build-fuzz/) and its path printed.
#
#   tests/fuzz/run.sh [SECONDS]          build and run both targets
#   FUZZ_DIR=/tmp/f tests/fuzz/run.sh 5  build somewhere else
#   tests/fuzz/run.sh --build-only       only build (e.g. to reproduce a finding:
#                                        build-fuzz/fuzz_config build-fuzz/artifacts/crash-...)
#
# The targets are compiled straight from the library sources they need (src/io and the
# headers), not through CMake, so the main build is untouched. New inputs a run finds
# go to $FUZZ_DIR/corpus/<target>/, not into the repository's seed corpus.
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
out=${FUZZ_DIR:-$root/build-fuzz}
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
# The io layer and what it uses (the ground's stable step for sim.dt; Ipopt's option
# registry and the adapter's trial solve, for ocp.ipopt and mpc.ipopt); everything else
# of the library is headers here.
sources=(src/io/config.cpp src/io/config_schema.cpp src/io/config_schema_ocp.cpp src/io/config_value.cpp src/io/config_rules.cpp
         src/io/key_suggestion.cpp src/io/format.cpp src/io/output.cpp src/core/instantiate.cpp
         src/sim/stable_step.cpp src/solvers/ipopt/registry.cpp src/solvers/ipopt/adapter.cpp)
san=(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
flags=(-std=c++17 -O1 -g "${san[@]}" -Iinclude -Isrc/io $(pkg-config --cflags eigen3 yaml-cpp ipopt)
       -DHROM_VERSION=\"fuzz\" -Wall -Wextra -Wno-unused-parameter)
libs=($(pkg-config --libs yaml-cpp ipopt))
mkdir -p "$out/obj" "$out/artifacts"
# Objects built with other flags or another compiler are rebuilt.
stamp="$CXX ${flags[*]}"
[ "$(cat "$out/obj/flags" 2>/dev/null)" = "$stamp" ] || { rm -f "$out"/obj/*.o "$out"/obj/*.d; echo "$stamp" >"$out/obj/flags"; }
jobs=$(nproc 2>/dev/null || echo 2)
echo "== fuzz: building in $out ($CXX, libFuzzer + ASan + UBSan)"
pids=()
compile() {  # src obj [extra flags]: rebuilt when the source or any header it includes is newer
  local src=$1 obj=$2
  shift 2
  if [ -f "$obj" ] && [ -f "$obj.d" ]; then
    local stale=0 dep
    for dep in $(sed -e 's/\\$//' -e 's/^[^:]*://' "$obj.d"); do
      [ "$dep" -nt "$obj" ] && { stale=1; break; }
    done
    [ $stale -eq 0 ] && return 0
  fi
  "$CXX" "${flags[@]}" "$@" -MMD -MF "$obj.d" -c "$src" -o "$obj"
}
objs=()
for s in "${sources[@]}" tests/fuzz/fuzz_config.cpp tests/fuzz/fuzz_overrides.cpp; do
  o="$out/obj/$(echo "$s" | tr / _).o"
  case "$s" in tests/fuzz/*) ;; *) objs+=("$o") ;; esac
  compile "$s" "$o" -fsanitize=fuzzer-no-link &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
for p in "${pids[@]}"; do wait "$p"; done
for t in fuzz_config fuzz_overrides; do
  "$CXX" -fsanitize=fuzzer "${san[@]}" "$out/obj/tests_fuzz_$t.cpp.o" "${objs[@]}" "${libs[@]}" -o "$out/$t"
done
[ $build_only -eq 1 ] && { echo "fuzz: built $out/fuzz_config $out/fuzz_overrides"; exit 0; }

# ---- run --------------------------------------------------------------------
export HROM_FUZZ_CONFIG=$root/config/husky_carbon.yaml
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for t in config overrides; do
  work="$out/corpus/$t"
  mkdir -p "$work"
  log="$out/fuzz_$t.log"
  echo "== fuzz: fuzz_$t for $seconds s (log $log)"
  rc=0
  "$out/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 -detect_leaks=1 \
    -print_final_stats=1 -dict=tests/fuzz/yaml.dict -artifact_prefix="$out/artifacts/$t-" \
    "$work" "tests/fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
  if [ $rc -ne 0 ]; then
    status=1
    echo "fuzz: fuzz_$t FAILED (exit $rc) after ${runs:-?} runs; the report:" >&2
    grep -E -A40 '^==[0-9]+==|runtime error|deadly signal|uncaught exception|Test unit written' "$log" | head -80 >&2 || tail -40 "$log" >&2
    ls -1 "$out/artifacts/$t-"* 2>/dev/null | sed 's/^/fuzz: reproducer: /' >&2 || true
  else
    echo "fuzz: fuzz_$t clean: ${runs:-?} runs in $seconds s, $cov, corpus $(ls "$work" | wc -l) + $(ls "tests/fuzz/corpus/$t" | wc -l) seeds"
  fi
done
exit $status
