#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Tunes fcu, elastic and fbff (docs/policies.md) on the paper's load profile:
# a grid over each policy's parameters, every point a `fbsched sweep` over
# SEEDS seeds at r = 0 and r = 0.1. Prints one row per point: mean tracking
# error over the seeds [mm] at r = 0 and r = 0.1, the worst seed at r = 0.1,
# the mean |U_actual - U_R| over 1-4 s, and the deadline misses of tau1 + tau2
# per run (r = 0.1).
# usage: scripts/tune-policies.sh [BIN_DIR] [SEEDS]   (default build/ci/bin, 10)
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$src/build/ci/bin}
seeds=${2:-10}
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# point POLICY LABEL SED-EXPRESSION: one grid point.
point() {
  sed -e "s|design: ../../data|design: $src/data|" -e "$3" "$src/deploy/scenarios/paper.yaml" \
    > "$tmp/s.yaml"
  "$bin/fbsched" sweep "$tmp/s.yaml" --policies "$1" --noise 0,0.1 --seeds "$seeds" \
    --out "$tmp/s.csv" > /dev/null 2> "$tmp/err" || { cat "$tmp/err"; exit 1; }
  "$py" - "$tmp/s.csv" "$1" "$2" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
def cell(r):
    return [x for x in rows if float(x["noise"]) == r]
e0 = statistics.mean(float(x["mean_error"]) for x in cell(0.0)) * 1e3
c1 = cell(0.1)
e1 = statistics.mean(float(x["mean_error"]) for x in c1) * 1e3
w1 = max(float(x["mean_error"]) for x in c1) * 1e3
du = statistics.mean(abs(float(x["u_actual_s%d" % s]) - 0.85) for x in c1 for s in (1, 2, 3))
miss = statistics.mean(int(x["misses_tau1"]) + int(x["misses_tau2"]) for x in c1)
print(f"{sys.argv[2]:8} {sys.argv[3]:28} {e0:8.4f} {e1:8.4f} {w1:8.4f} {du:7.4f} {miss:7.1f}")
PY
}

echo "policy   parameters                   r=0 [mm] r=0.1    worst   |dU|    misses"
for kp in 0 0.2 0.5; do
  for ki in 0.25 0.5 0.75 1.0; do
    point fcu "kp=$kp ki=$ki" "s|fcu: {kp: 0.0, ki: 0.75}|fcu: {kp: $kp, ki: $ki}|"
  done
done
for lambda in 0 0.5 0.8 0.95; do
  for c in "1, 1" "2, 1" "1, 2"; do
    point elastic "lambda=$lambda e=[$c]" \
      "s|exec_lambda: 0.5|exec_lambda: $lambda|;s|coefficients: \[1, 1\]|coefficients: [$c]|"
  done
done
for lambda in 0 0.3 0.5 0.8 0.95; do
  point fbff "lambda=$lambda" "s|exec_lambda: 0.5|exec_lambda: $lambda|"
done
