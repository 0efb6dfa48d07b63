#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Compares the feedback-scheduling policies (issue 15, points 2, 4 and 7):
#  1. tails:       every policy at every r over --seeds seeds (1000), with the
#                  PID given the assigned period (the paper) and the measured
#                  interval (pid: {h: measured});
#  2. table:       every policy x load profile x r over --table-seeds seeds;
#  3. calibration: the PID search of docs/results.md for each initial
#                  derivative state (pid: {initial: zero | bumpless});
#  4. runs:        one run per policy (seed 1, r = 0.1), plotted like the
#                  paper's Figs 5-8 by tools/plot.py;
# then tools/compare.py writes OUT/tables.md and the plots under IMG.
#
# usage: scripts/compare-policies.sh [--seeds N] [--table-seeds N] [--calibration-seeds N]
#          [--noise r1,r2,...] [--table-noise r1,...] [--threshold MM] [--jobs J]
#          [--out DIR] [--img DIR] [--bin DIR] [--calibration-rows all|paper]
# Defaults: 1000 / 1000 / 10 seeds, r = 0,0.05,...,0.3, table r = 0,0.1,0.2,
# threshold 0.6 mm, 2 jobs, results/compare, docs/img, build/release/bin
# (built if missing), all the calibration rows (`paper`: only the shipped
# Ti = 0.7 s, Td = 0.07 s, for a quick check). Runs everything under `nice -n 10`.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=1000 table_seeds=1000 calibration_seeds=10
noise=0,0.05,0.1,0.15,0.2,0.25,0.3 table_noise=0,0.1,0.2 threshold=0.6 jobs=2
out=results/compare img=docs/img bin= calibration_rows=all
while [ $# -gt 0 ]; do
  case $1 in
    --seeds) seeds=$2 ;;
    --table-seeds) table_seeds=$2 ;;
    --calibration-seeds) calibration_seeds=$2 ;;
    --noise) noise=$2 ;;
    --table-noise) table_noise=$2 ;;
    --threshold) threshold=$2 ;;
    --jobs) jobs=$2 ;;
    --out) out=$2 ;;
    --img) img=$2 ;;
    --bin) bin=$2 ;;
    --calibration-rows) calibration_rows=$2 ;;
    *) echo "compare-policies.sh: unknown option '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
  [ $# -ge 2 ] || { echo "compare-policies.sh: $1 needs a value" >&2; exit 2; }
  shift 2
done
case $calibration_rows in all | paper) ;; *)
  echo "compare-policies.sh: --calibration-rows must be all or paper, got '$calibration_rows'" >&2
  exit 2 ;;
esac
py=/usr/bin/python3
[ -x "$py" ] || { echo "compare-policies.sh: $py is missing (scripts/install-deps.sh)" >&2; exit 1; }
if [ -z "$bin" ]; then
  bin=build/release/bin
  if [ ! -x "$bin/fbsched" ]; then
    cmake --preset release >/dev/null
    nice -n 10 cmake --build --preset release -j2 --target fbsched
  fi
fi
fbsched=$bin/fbsched
[ -x "$fbsched" ] || { echo "compare-policies.sh: $fbsched is missing" >&2; exit 1; }
start=$(date +%s)
paper=deploy/scenarios/paper.yaml
# Every registered policy, open and ideal (the references) first.
policies=$( { echo open; echo ideal; "$fbsched" policies --names | grep -vx 'open\|ideal'; } | paste -sd, -)
# Load profiles: the paper's Table 3, then the shipped variants of paper.yaml
# that change only its load (step, ramp to 150 %, bursty, execution times x 1.5).
profiles=(paper)
for p in step ramp150 bursty slow-cpu; do
  [ -e "deploy/scenarios/$p.yaml" ] && profiles+=("$p")
done

rm -rf "$out"
mkdir -p "$out/scenarios" "$out/tails" "$out/table" "$out/calibration" "$out/runs"
sweep() {  # sweep SCENARIO OUT_PREFIX SEEDS NOISE [POLICIES]: tables in PREFIX.txt
  if ! nice -n 10 "$fbsched" sweep "$1" --policies "${5:-$policies}" --noise "$4" --seeds "$3" \
    --jobs "$jobs" --threshold "$threshold" --out "$2-runs.csv" --stats "$2-stats.csv" \
    >"$2.txt" 2>"$2.log"; then
    cat "$2.log" >&2
    echo "compare-policies.sh: the sweep of $1 failed" >&2
    exit 1
  fi
}

echo "compare-policies.sh: policies $policies; profiles ${profiles[*]}"
echo "== 1. tails: $seeds seeds, r = $noise, h assigned and measured"
for h in assigned measured; do
  echo "$out/scenarios/paper-h-$h.yaml paper-h-$h pid.h=$h"
done | $py tools/compare.py variants "$paper"
for h in assigned measured; do
  sweep "$out/scenarios/paper-h-$h.yaml" "$out/tails/h-$h" "$seeds" "$noise"
done

echo "== 2. table: $table_seeds seeds, r = $table_noise, profiles ${profiles[*]}"
for p in "${profiles[@]}"; do
  src=deploy/scenarios/$p.yaml
  [ "$p" = paper ] && src=$paper
  sweep "$src" "$out/table/$p" "$table_seeds" "$table_noise"
done

echo "== 3. calibration: $calibration_seeds seeds"
# Ti, Td, derivative: the search of docs/results.md, and the bumpless recalibration.
rows=("0.24 0.0625 error" "0.48 0.0625 error" "0.48 0.083 error" "0.6 0.07 error"
      "0.63 0.07 error" "0.65 0.07 error" "0.7 0.07 error" "0.96 0.0625 error"
      "1.92 0.083 error" "0.7 0.104 error" "0.48 0.0625 measurement" "0.96 0.083 measurement")
[ "$calibration_rows" = all ] || rows=("0.7 0.07 error")
for initial in zero bumpless; do
  for row in "${rows[@]}"; do
    set -- $row
    tag=${initial}_$1_$2_$3
    echo "$out/scenarios/cal-$tag.yaml paper-$tag pid.initial=$initial pid.Ti=$1 pid.Td=$2" \
      "pid.derivative=$3"
  done
done | $py tools/compare.py variants "$paper"
for f in "$out"/scenarios/cal-*.yaml; do
  tag=$(basename "$f" .yaml)
  sweep "$f" "$out/calibration/${tag#cal-}" "$calibration_seeds" 0,0.1,0.2 open,ideal,ffs
done

echo "== 4. one run per policy (seed 1, r = 0.1), plotted like Figs 5-8"
runs=()
for p in ${policies//,/ }; do
  nice -n 10 "$fbsched" simulate "$paper" --policy "$p" --noise 0.1 --seed 1 --out "$out/runs/$p" --quiet
  runs+=("$out/runs/$p")
done
nice -n 10 $py tools/plot.py "${runs[@]}" --out "$out/runs" >/dev/null
mkdir -p "$img"
for p in ${policies//,/ }; do
  cp "$out/runs/$p/trajectory.png" "$img/policy-$p-trajectory.png"
  cp "$out/runs/$p/periods.png" "$img/policy-$p-periods.png"
done
cp "$out/runs/error-comparison.png" "$img/policy-error-comparison.png"

nice -n 10 $py tools/compare.py report "$out" --img "$img"
echo "compare-policies.sh: done in $(($(date +%s) - start)) s; tables in $out/tables.md, plots in $img/"
