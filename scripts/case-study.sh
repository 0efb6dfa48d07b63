#!/usr/bin/env bash
# The main job: installs the dependencies, builds, runs the paper's case study
# (open loop, ideal, and the fuzzy scheduler at r = 0.1), prints the results
# table and writes the plots under results/case-study/.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$(id -u)" -eq 0 ]; then
  scripts/install-deps.sh
else
  echo "case-study.sh: not root, assuming the dependencies are installed (scripts/install-deps.sh)"
fi
export CCACHE_DIR=${CCACHE_DIR:-$PWD/build/.ccache}
cmake --preset release >/dev/null
cmake --build --preset release -j2 --target fbsched
fbsched=build/release/bin/fbsched
out=results/case-study
rm -rf "$out"
scenario=deploy/scenarios/paper.yaml
"$fbsched" simulate "$scenario" --policy open --out "$out/open" --quiet
"$fbsched" simulate "$scenario" --policy ideal --out "$out/ideal" --quiet
"$fbsched" simulate "$scenario" --policy ffs --noise 0.1 --out "$out/ffs-r0.1" --quiet
"$fbsched" sweep "$scenario" --seeds 10 --out "$out/sweep.csv"
/usr/bin/python3 tools/plot.py "$out/open" "$out/ideal" "$out/ffs-r0.1" --out "$out"
echo "case-study.sh: traces, summaries and plots are in $out/"
