#!/usr/bin/env bash
# Sanitizers and fuzzing (issue 7, docs/reliability.md):
#  1. the asan preset (g++, -fsanitize=address,undefined): builds the tests and
#     runs them, minus the slowest 50-digit cases (the asan test preset's exclude
#     filter, listed in docs/reliability.md);
#  2. the fuzz preset (clang, libFuzzer + ASan + UBSan): runs each fuzz target
#     for FUZZ_SECONDS (default 60) from the committed seed corpus.
# Exits non-zero on a build failure, a failing test, a sanitizer report or a
# fuzzer crash; a crash input is left in build/fuzz/ as crash-<target>-*.
set -euo pipefail
cd "$(dirname "$0")/.."

fuzz_seconds=${FUZZ_SECONDS:-60}

echo "== asan: configure, build, test"
cmake --preset asan
cmake --build --preset asan
ctest --preset asan

echo "== fuzz: configure, build"
cmake --preset fuzz
cmake --build --preset fuzz

# Each target with its seed corpus and dictionary; the readers' target exists
# once include/crushprob/io/csv.hpp does.
targets="scene_file scene_probability"
if [ -f include/crushprob/io/csv.hpp ]; then targets="$targets readers"; fi
for target in $targets; do
  case $target in
    readers) corpus=tests/fuzz/corpus/readers; dict=() ;;
    *) corpus=tests/fuzz/corpus/scene_file; dict=(-dict=tests/fuzz/scene.dict) ;;
  esac
  echo "== fuzz: $target for ${fuzz_seconds} s"
  # New inputs go to a scratch directory; the committed corpus is only read.
  scratch=build/fuzz/corpus-$target
  mkdir -p "$scratch"
  log=build/fuzz/$target.log
  status=0
  ./build/fuzz/tests/fuzz/fuzz_$target \
    -max_total_time="$fuzz_seconds" -timeout=60 -rss_limit_mb=4096 \
    "${dict[@]}" -print_final_stats=1 \
    -artifact_prefix="build/fuzz/crash-$target-" \
    "$scratch" "$corpus" >"$log" 2>&1 || status=$?
  # The run's size and outcome; the whole log stays in build/fuzz/.
  grep -E "^(#[0-9]+ +(INITED|DONE)|stat::number_of_executed_units|Done )" "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log" >&2
    echo "fuzz_$target failed (exit $status): see $log and build/fuzz/crash-$target-*" >&2
    exit 1
  fi
done
echo "== reliability: all passed"
