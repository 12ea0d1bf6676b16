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
#  3. the four fuzz targets side by side, each for FUZZ_SECONDS (default 120) of
#     wall time from its committed seed corpus (the corpus is only read; new
#     inputs go to build/asan/fuzz/), with libFuzzer's -seed=FUZZ_SEED
#     (default 1; 0 lets libFuzzer draw one): a fixed seed makes a gate of
#     what would otherwise be a lottery. The run then draws the same sequence of
#     inputs on any machine for as long as it lasts, so a longer seeded run made
#     before landing (docs/reliability.md) covers what CI runs; exploring afresh is
#     FUZZ_SEED=0 with a larger FUZZ_SECONDS.
# Exits non-zero on a build failure, a failing test, a sanitizer report or a
# fuzzer crash; a crash input is left as build/asan/fuzz/crash-<target>-*,
# to be copied into tests/fuzz/regressions/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."

fuzz_seconds=${FUZZ_SECONDS:-120}
fuzz_seed=${FUZZ_SEED:-1}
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
targets="scene_file scene_probability scene_curve readers"
# The four targets run side by side, each for FUZZ_SECONDS of wall time: on the
# two cores of the CI machine that is half a core each, so the default of 120 s
# gives each the 60 s of CPU it had when they ran one after another, in half the
# wall time (-timeout, wall time too, is raised from 60 to 90 s).
fuzz_one() {
  local target=$1 corpus dict
  case $target in
    readers) corpus=tests/fuzz/corpus/readers; dict=tests/fuzz/readers.dict ;;
    *) corpus=tests/fuzz/corpus/scene_file; dict=tests/fuzz/scene.dict ;;
  esac
  local scratch=$fuzz_dir/corpus-$target status=0
  mkdir -p "$scratch"
  ./build/asan/tests/fuzz/fuzz_$target \
    -max_total_time="$fuzz_seconds" -timeout=90 -rss_limit_mb=4096 \
    -dict="$dict" -seed="$fuzz_seed" -print_final_stats=1 \
    -artifact_prefix="$fuzz_dir/crash-$target-" \
    "$scratch" "$corpus" >"$fuzz_dir/$target.log" 2>&1 || status=$?
  echo "$status" >"$fuzz_dir/$target.status"
}
echo "== reliability: fuzz_{${targets// /,}} side by side for ${fuzz_seconds} s, seed ${fuzz_seed}"
for target in $targets; do fuzz_one "$target" & done
wait
failed=0
for target in $targets; do
  log=$fuzz_dir/$target.log
  status=$(cat "$fuzz_dir/$target.status")
  # The run's size and outcome; the whole log stays in build/asan/fuzz/.
  echo "-- fuzz_$target (exit $status)"
  grep -E "^(#[0-9]+[[:space:]]+(INITED|DONE)|stat::number_of_executed_units|Done )" "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log" >&2
    echo "fuzz_$target failed (exit $status): see $log and $fuzz_dir/crash-$target-*" >&2
    failed=1
  fi
done
[ "$failed" -eq 0 ] || exit 1
stage_done "fuzzers"
echo "== reliability: all passed"
