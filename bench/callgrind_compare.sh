#!/usr/bin/env bash
# Instruction counts (valgrind callgrind) of P(F̄) per scene, for the headers of
# two revisions: machine-independent before/after numbers where timings are noisy.
#   bench/callgrind_compare.sh [BEFORE_REV] [AFTER_REV]   (defaults: 20e6211 HEAD)
# Prints, per scene, instructions per P(F̄) evaluation with each revision's headers
# in the steady state: the driver's Ir at 3P passes minus that at P passes, over
# the 60P evaluations between. (Subtracting the "none" run instead counts the
# one-time set-up, the Kronrod rules formed at first use and the dynamic
# linker's work, which differ from build to build: at 30 points they had added
# 330 instructions per point to Eq. 7 and 860-1660 to Eq. 15.)
set -euo pipefail
cd "$(dirname "$0")/.."
before=${1:-20e6211}
after=${2:-HEAD}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for rev in "$before" "$after"; do
  mkdir -p "$work/$rev"
  git archive "$rev" include | tar -x -C "$work/$rev"
  g++ -O3 -DNDEBUG -std=c++17 -I"$work/$rev/include" -I/usr/include/eigen3 bench/callgrind_driver.cpp -o "$work/$rev/driver"
done
ir() {  # ir DRIVER SCENE TOL PASSES: total instructions of one driver run
  valgrind --tool=callgrind --callgrind-out-file="$work/out" "$1" "$2" "$3" "$4" >/dev/null 2>"$work/log"
  grep -o 'Collected : [0-9]*' "$work/log" | grep -o '[0-9]*$'
}
printf "%-6s %-8s %18s %18s %8s\n" scene tol "Ir/point $before" "Ir/point $after" ratio
for case in "eq7 1e-12 1" "eq8 1e-12 20" "eq15 1e-4 1" "eq15 1e-12 1" "eq13 1e-10 1" "call 1e-12 1"; do
  set -- $case
  per=()
  for rev in "$before" "$after"; do
    once=$(ir "$work/$rev/driver" "$1" "$2" "$3")
    thrice=$(ir "$work/$rev/driver" "$1" "$2" "$(( 3 * $3 ))")
    per+=("$(( (thrice - once) / (60 * $3) ))")
  done
  printf "%-6s %-8s %18s %18s %8.2f\n" "$1" "$2" "${per[0]}" "${per[1]}" "$(echo "${per[0]} / ${per[1]}" | bc -l)"
done
