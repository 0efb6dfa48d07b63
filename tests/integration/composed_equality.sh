#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 9: a composed run (the component nodes on one runtime over the
# in-process transport) writes the same bytes as `fbsched simulate` (all but
# the provenance member of summary.json: same_outputs.sh, docs/outputs.md).
# usage: composed_equality.sh BIN_DIR SOURCE_DIR POLICY NOISE
set -u
bin=$1 src=$2 policy=$3 noise=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scenario="$src/deploy/scenarios/paper.yaml"
timeout -s KILL 60 "$bin/fbsched" simulate "$scenario" --policy "$policy" --noise "$noise" \
  --out "$tmp/ref" --quiet || { echo "FAIL: fbsched simulate"; exit 1; }
timeout -s KILL 60 "$bin/fbsched" simulate "$scenario" --policy "$policy" --noise "$noise" \
  --out "$tmp/composed" --composed > "$tmp/composed.out" 2>&1 || {
  echo "FAIL: fbsched simulate --composed"; cat "$tmp/composed.out"; exit 1; }
fail=0
"$(dirname "$0")/same_outputs.sh" "$tmp/ref" "$tmp/composed" || fail=1
# The composed logger also writes events.csv, as a distributed one does.
[ -s "$tmp/composed/events.csv" ] || { echo "FAIL: no events.csv"; fail=1; }
grep -E "mean tracking error" "$tmp/composed.out"
exit $fail
