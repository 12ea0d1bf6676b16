#!/usr/bin/env bash
# The README's main job: builds the project and reproduces the paper's Figs. 1-9
# from the DEM kernel into out/ (CSV, PNG, summary.txt); PARTICLES=8943 is the paper.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release
mkdir -p out
cli=build/release/examples/cli/crushprob
for scene in fig6_eq7 fig6_eq7_normalised fig6_eq8 fig9_eq15; do
  "$cli" curve "examples/scenes/$scene.json" --fbar-range 10:300:59 > "out/$scene.csv"
  echo "main-job: wrote out/$scene.csv"
done
# The figures: DEM runs (reused when finished), fits, predictions, CSV and PNG.
particles=${PARTICLES:-2000}
mkdir -p out/fig6 out/fig9
build/release/examples/figures/fig6 --particles "$particles" --threads "${THREADS:-2}" --out out/fig6 | tee out/fig6/summary.txt
build/release/examples/figures/fig9 --particles "$particles" --threads "${THREADS:-2}" --out out/fig9 --nocrush out/fig6/nocrush | tee out/fig9/summary.txt
