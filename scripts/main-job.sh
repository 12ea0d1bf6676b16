#!/usr/bin/env bash
# The README's main job: builds the project and reproduces the paper's Fig. 6
# and Fig. 9 prediction curves into out/ (CSV, one file per equation).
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
