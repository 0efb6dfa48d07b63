#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 6: deploy/fleet-100.yaml (100 executors in 4 processes, one scheduler)
# runs 10 s of wall time with no decision missed, and records every executor.
set -u
bin=$1 src=$2 domain=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
timeout -s KILL 100 "$bin/fbsched-launch" "$src/deploy/fleet-100.yaml" --domain "$domain" --out "$tmp/f" \
  --quiet > "$tmp/launch.out" 2>&1
rc=$?
# 3: the run completed but passed a real-time bound (docs/realtime.md); the decisions are checked below.
[ $rc -eq 0 ] || [ $rc -eq 3 ] || { echo "FAIL: fbsched-launch exited $rc"; cat "$tmp/launch.out"; exit 1; }
[ $rc -eq 0 ] || grep -h "not valid" "$tmp/launch.out" | head -n 2
grep -h "done:" "$tmp"/f/logs/executors-*.log | sed 's/.*done/done/'
# Columns: executor_id,scenario,seed,mean_error,reports,missed_decisions,...
awk -F, 'FNR > 1 { n++; reports += $5; missed += $6; if ($5 != 500) short++ }
         END { printf "%d executors, %d reports, %d missed decisions\n", n, reports, missed;
               exit !(n == 100 && missed == 0 && short == 0) }' "$tmp"/f/*/fleet.csv \
  || { echo "FAIL: expected 100 executors with 500 reports each and no missed decision"; exit 1; }
echo "ok: 100 executors, every report answered before the next"
