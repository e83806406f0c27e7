#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/fuzz_*.cpp) with clang under AddressSanitizer
# and UndefinedBehaviorSanitizer in build-fuzz/, then runs each for a bounded time.
#
#   tools/fuzz.sh [SECONDS] [TARGET...]    # default: 60 s each; scene_file obj triangle_soup
#
# Each target starts from its seed corpus, tests/fuzz/corpus/<target>/ (read only), and
# keeps what it finds in build-fuzz/corpus/<target>/, so a second run goes on from there.
# A crash, sanitizer report, leak, timeout (10 s) or out-of-memory (2 GB) stops the target,
# writes the input to build-fuzz/artifacts/<target>/ and makes the script fail; a fixed
# crash becomes a regression file in tests/fuzz/regressions/<target>/ (ctest
# test_fuzz_regressions replays them). Longer runs by hand, e.g. an hour on two cores:
#   build-fuzz/fuzz_obj -max_total_time=3600 -jobs=2 -workers=2 build-fuzz/corpus/obj tests/fuzz/corpus/obj
# and to replay one input: build-fuzz/fuzz_obj FILE.
# FACET_FUZZ_SEED=N fixes libFuzzer's random seed and FACET_FUZZ_RUNS=M stops a target after
# M inputs (SECONDS still caps it). CI runs seed 1 for 20000 inputs a target: a bounded run
# that starts the same way on every machine (the renderer's worker threads vary coverage
# feedback a little, so later inputs can differ), run clean before each change lands.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene_file obj triangle_soup)
cxx=${FACET_FUZZ_CXX:-clang++-14}

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DFACET_SANITIZE=address,undefined -DFACET_BUILD_FUZZERS=ON -DFACET_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/artifacts/$t"
  log="build-fuzz/fuzz_$t.log"
  echo "== fuzz_$t: ${seconds} s"
  status=0
  fixed=()  # the seed and the input count, when given
  [ -z "${FACET_FUZZ_SEED:-}" ] || fixed+=(-seed="$FACET_FUZZ_SEED")
  [ -z "${FACET_FUZZ_RUNS:-}" ] || fixed+=(-runs="$FACET_FUZZ_RUNS")
  "build-fuzz/fuzz_$t" "${fixed[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/artifacts/$t/" "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" >"$log" 2>&1 || status=$?
  # The last status line (executions, coverage, corpus) and the final statistics.
  grep -E '^#[0-9]+' "$log" | tail -n 1 || true
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$log" || true
  if [ "$status" -ne 0 ]; then
    echo "fuzz_$t FAILED (exit $status); the report:"
    grep -E -A 30 '==ERROR|runtime error|ERROR: libFuzzer|SUMMARY' "$log" | head -n 60 || tail -n 40 "$log"
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: ${failed[*]} failed; inputs in build-fuzz/artifacts/"
  exit 1
fi
echo "fuzz.sh: ${targets[*]}: no crash in ${FACET_FUZZ_RUNS:+${FACET_FUZZ_RUNS} inputs or }${seconds} s each"
