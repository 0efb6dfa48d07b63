#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Whether two run directories hold the same outputs (docs/outputs.md, "What the
# equality tests compare"): the five trace CSVs byte for byte, and summary.json
# byte for byte up to its last member, "provenance" (who ran it, where and when).
# usage: same_outputs.sh REF_DIR RUN_DIR    exit 0 when the same, 1 otherwise
set -u
ref=$1 run=$2
fail=0
for f in trajectory.csv scheduler.csv periods.csv utilisation.csv jobs.csv; do
  if cmp -s "$ref/$f" "$run/$f"; then
    echo "same bytes: $f ($(wc -c < "$ref/$f") bytes)"
  else
    echo "FAIL: $f differs"; diff "$ref/$f" "$run/$f" | head -n 5; fail=1
  fi
done
# Everything before the line that opens "provenance"; each file must have one.
cut_provenance() { sed '/^  "provenance": {$/,$d' "$1"; }
for d in "$ref" "$run"; do
  grep -q '^  "provenance": {$' "$d/summary.json" 2>/dev/null ||
    { echo "FAIL: $d/summary.json has no provenance member"; fail=1; }
done
if cmp -s <(cut_provenance "$ref/summary.json") <(cut_provenance "$run/summary.json"); then
  echo "same bytes: summary.json without provenance ($(cut_provenance "$ref/summary.json" | wc -c) bytes)"
else
  echo "FAIL: summary.json differs"
  diff <(cut_provenance "$ref/summary.json") <(cut_provenance "$run/summary.json") | head -n 5; fail=1
fi
exit $fail
