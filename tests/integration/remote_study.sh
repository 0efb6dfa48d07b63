#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 12, point 5: the remote-loop study's one command, on a tiny grid (open loop, 0 and 2 ms,
# 10 % loss, one seed): one CSV row per run with a verdict, both plots and the tables.
# Skips (77) without root/netns, as the script does.
# usage: remote_study.sh BIN_DIR SOURCE_DIR
set -u
bin=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bash "$src/scripts/remote-study.sh" --delays 0,2 --losses 0.1 --policies open --seeds 1 \
  --bin "$bin" --out "$tmp/out" --img "$tmp/img" > "$tmp/log" 2>&1
rc=$?
cat "$tmp/log"
[ $rc -eq 77 ] && exit 77
[ $rc -eq 0 ] || { echo "FAIL: remote-study.sh exited $rc"; exit 1; }
fail=0
rows=$(tail -n +2 "$tmp/out/runs.csv" | wc -l)
[ "$rows" -eq 3 ] || { echo "FAIL: $rows runs in runs.csv, expected 3"; fail=1; }
# Every run ended with a summary and its verdict (a real-time run on a loaded machine may be
# degraded, or diverge: the study reports that; a run with no summary is a failure).
awk -F, 'NR > 1 && $7 !~ /^(valid|degraded|diverged)$/ { print "FAIL: run " NR - 1 ": verdict " $7; bad = 1 }
         END { exit bad }' "$tmp/out/runs.csv" || fail=1
for f in remote-delay.png remote-loss.png; do
  [ -s "$tmp/img/$f" ] || { echo "FAIL: $f not written"; fail=1; }
done
grep -q '^| 2 ms | ' "$tmp/out/table.md" || { echo "FAIL: no 2 ms row in the table"; fail=1; }
exit $fail
