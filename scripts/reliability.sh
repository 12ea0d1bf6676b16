#!/usr/bin/env bash
# Sanitizers, the clang -Werror build and bounded fuzzing (issue 7,
# docs/reliability.md), all from ONE build, the asan preset: clang 14 with
# -fsanitize=address,undefined -fno-sanitize-recover=undefined and
# -Wall -Wextra -Wpedantic -Werror, every target the tests run plus the
# libFuzzer binaries (CRUSHPROB_FUZZ=ON); the programs no test runs there (the
# benchmarks, the figure programs) are compile-checked with -fsyntax-only
# (CRUSHPROB_SYNTAX_ONLY_PROGRAMS=ON).
#  1. configure and build it: the whole tree compiles warning-free under clang;
#  2. ctest --preset asan: the tests under the sanitizers, minus the exclusions
#     of the asan test preset (listed, with the reason, in docs/reliability.md);
#  3. each fuzz target for FUZZ_SECONDS (default 60) from its committed seed
#     corpus (the corpus is only read; new inputs go to build/asan/fuzz/).
# Exits non-zero on a build failure, a failing test, a sanitizer report or a
# fuzzer crash; a crash input is left as build/asan/fuzz/crash-<target>-*,
# to be copied into tests/fuzz/regressions/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."

fuzz_seconds=${FUZZ_SECONDS:-60}
stage_start=$SECONDS
stage_done() { echo "== reliability: $1 took $((SECONDS - stage_start)) s"; stage_start=$SECONDS; }

echo "== reliability: configure and build the asan preset (clang, ASan + UBSan, -Werror)"
cmake --preset asan
cmake --build --preset asan
stage_done "asan build"

echo "== reliability: tests under ASan + UBSan"
ctest --preset asan
stage_done "asan tests"

fuzz_dir=build/asan/fuzz
mkdir -p "$fuzz_dir"
for target in scene_file scene_probability readers; do
  case $target in
    readers) corpus=tests/fuzz/corpus/readers; dict=tests/fuzz/readers.dict ;;
    *) corpus=tests/fuzz/corpus/scene_file; dict=tests/fuzz/scene.dict ;;
  esac
  echo "== reliability: fuzz_$target for ${fuzz_seconds} s"
  scratch=$fuzz_dir/corpus-$target
  mkdir -p "$scratch"
  log=$fuzz_dir/$target.log
  status=0
  ./build/asan/tests/fuzz/fuzz_$target \
    -max_total_time="$fuzz_seconds" -timeout=60 -rss_limit_mb=4096 \
    -dict="$dict" -print_final_stats=1 \
    -artifact_prefix="$fuzz_dir/crash-$target-" \
    "$scratch" "$corpus" >"$log" 2>&1 || status=$?
  # The run's size and outcome; the whole log stays in build/asan/fuzz/.
  grep -E "^(#[0-9]+[[:space:]]+(INITED|DONE)|stat::number_of_executed_units|Done )" "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log" >&2
    echo "fuzz_$target failed (exit $status): see $log and $fuzz_dir/crash-$target-*" >&2
    exit 1
  fi
  stage_done "fuzz_$target"
done
echo "== reliability: all passed"
