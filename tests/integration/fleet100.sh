#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 6: deploy/fleet-100.yaml (100 executors in 4 processes, one scheduler)
# runs 10 s of wall time and records every executor, each answered for all of its reports; a
# decision missed is allowed only in a run that says it was degraded (exit 3: a real-time bound
# passed on a loaded machine), never in one that exits 0. Zero missed under load is a benchmark
# figure (tools/bench-fleet.sh, docs/performance.md), not a timed test.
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
awk -F, -v degraded=$(( rc == 3 )) 'FNR > 1 { n++; reports += $5; missed += $6; if ($5 != 500) short++ }
         END { printf "%d executors, %d reports, %d missed decisions\n", n, reports, missed;
               exit !(n == 100 && short == 0 && (missed == 0 || degraded)) }' "$tmp"/f/*/fleet.csv \
  || { echo "FAIL: expected 100 executors with 500 reports each, and no missed decision unless the run says degraded"; exit 1; }
echo "ok: 100 executors with 500 reports each$([ $rc -eq 3 ] && echo ' (degraded run: missed decisions allowed)')"
