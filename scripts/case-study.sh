#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main job: installs the dependencies, builds, and runs the paper's case
# study as a multi-process DDS deployment on this host (plant, executor,
# scheduler and logger as separate processes, mixed Fast DDS / Cyclone DDS,
# on loopback), once per policy: open loop, ideal, and the fuzzy scheduler at
# r = 0.1. Prints each run's results table, a 10-seed sweep table (in
# process), and writes the plots under results/case-study/.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/prelude.sh
cmake --preset release >/dev/null
cmake --build --preset release -j2
bin=build/release/bin
out=results/case-study
rm -rf "$out"
for run in "open 0" "ideal 0" "ffs 0.1"; do
  set -- $run
  echo
  echo "=== distributed run: policy $1, r = $2 (deploy/paper-mixed.yaml) ==="
  "$bin/fbsched-launch" deploy/paper-mixed.yaml --set policy="$1" --set noise="$2" --out "$out/$1" --quiet
done
echo
echo "=== sweep: policies x r x 10 seeds, in process ==="
"$bin/fbsched" sweep deploy/scenarios/paper.yaml --seeds 10 --out "$out/sweep.csv"
/usr/bin/python3 tools/plot.py "$out/open" "$out/ideal" "$out/ffs" --out "$out"
echo "case-study.sh: traces, summaries, logs and plots are in $out/"
