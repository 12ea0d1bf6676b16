#!/bin/sh
# Runs crushprob-dem and LAMMPS (gran/hooke/history) on the same prepared
# sample for the same number of steps and prints atom-steps/s side by side:
# medians of REPEATS runs, wall-clock and per CPU-second (the machine is
# shared, so the CPU-time figure is the steadier one).
#
# usage: run_bench.sh STATE_FILE PARTICLES [STEPS] [REPEATS]
#   STATE_FILE  a crushprob-dem state (--prepared or --save-final)
# environment: DEM (path to crushprob-dem), LMP (lmp), GAMMA_N, GAMMA_T (1/s)
set -eu
state=$1
particles=$2
steps=${3:-5000}
repeats=${4:-3}
dem=${DEM:-build/release/examples/dem/crushprob-dem}
lmp=${LMP:-lmp}
gn=${GAMMA_N:-2e5}
gt=${GAMMA_T:-1e5}
# On a shared machine spinning OpenMP threads lose their time slices at every
# barrier (measured: 25x slower with 2 threads under load); sleeping waits do not.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The data file for LAMMPS and the wall positions, from the same state.
vars=$("$dem" --particles "$particles" --prepared "$state" --bench-steps 1 --lammps-data "$work/sample.data" 2>/dev/null |
       sed -n 's/^lammps: //p')

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

dem_rate() {  # threads damping-args... -> "wall cpu" rates per run
    threads=$1; shift
    for r in $(seq "$repeats"); do
        "$dem" --particles "$particles" --prepared "$state" --bench-steps "$steps" --threads "$threads" "$@" 2>/dev/null |
            sed -n 's/.*atom-steps\/s \([0-9.e+]*\) (per cpu-second \([0-9.e+]*\)).*/\1 \2/p'
    done
}

lmp_rate() {  # ranks -> "wall cpu" per run; cpu from the loop time and LAMMPS's "% CPU use"
    ranks=$1
    for r in $(seq "$repeats"); do
        if [ "$ranks" = 1 ]; then run="$lmp"; else run="mpirun --allow-run-as-root --oversubscribe -np $ranks $lmp"; fi
        (cd "$work" && $run -in "$here/in.compress.lmp" -log none -screen none -var data "$work/sample.data" \
            -var steps "$steps" -var gn "$gn" -var gt "$gt" $vars -log "$work/log.lammps" >/dev/null 2>&1)
        awk -v n="$particles" -v s="$steps" -v ranks="$ranks" '
            /^Loop time of/ {loop=$4}
            /% CPU use/ {cpu=$1+0}
            END {printf "%g %g\n", n*s/loop, n*s/(loop*cpu/100*ranks)}' "$work/log.lammps"
    done
}

report() {  # label, lines of "wall cpu"
    label=$1
    runs=$(cat)
    w=$(echo "$runs" | awk '{print $1}' | median)
    c=$(echo "$runs" | awk '{print $2}' | median)
    printf "%-44s %12.4g %14.4g\n" "$label" "$w" "$c"
}

printf "%s atoms, %s steps, median of %s runs, load average: %s\n" "$particles" "$steps" "$repeats" "$(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-44s %12s %14s\n" "engine" "atom-steps/s" "per cpu-second"
dem_rate 1 | report "crushprob-dem, 1 thread, local damping"
dem_rate 2 | report "crushprob-dem, 2 threads, local damping"
dem_rate 1 --damping viscous --gamma-n "$gn" --gamma-t "$gt" | report "crushprob-dem, 1 thread, viscous"
dem_rate 2 --damping viscous --gamma-n "$gn" --gamma-t "$gt" | report "crushprob-dem, 2 threads, viscous"
lmp_rate 1 | report "LAMMPS gran/hooke/history, 1 rank"
lmp_rate 2 | report "LAMMPS gran/hooke/history, 2 MPI ranks"
