#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Decision latency of one scheduler steering N executors in real time
# (T_FS = 20 ms, so N * 50 decisions per second), per vendor: report
# published -> command received by the executor, p50 / p99 / max, missed
# decisions, and the scheduler's CPU use. The executors run in one process
# with local plants, so what is measured is the scheduling loop.
# usage: tools/bench-fleet.sh [BUILD_DIR] [SECONDS] [N...]
#   FBSCHED_BENCH_DOMAIN: the DDS domain of every run, one after the other (default 90),
#   as tools/bench-transport.sh
#   BUSY_LOOPS: competing busy loops (default 0) running through every run
set -euo pipefail
build=${1:-build/release}
secs=${2:-5}
shift $(( $# >= 2 ? 2 : $# ))
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(1 10 100 1000)
bin=$build/bin
src=$(cd "$(dirname "$0")/.." && pwd)
scenario=$src/deploy/scenarios/paper.yaml
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done; rm -rf "$tmp"; }
trap cleanup EXIT
for _ in $(seq "${BUSY_LOOPS:-0}"); do
  bash -c 'while :; do :; done' &
  pids+=("$!")
done
tck=$(getconf CLK_TCK)
echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'), cpu: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, ${secs} s per run, ${BUSY_LOOPS:-0} busy loops, load $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-11s %6s %10s %9s %9s %9s %8s %14s\n" vendor N decisions/s p50_us p99_us max_us missed scheduler_cpu
domain=${FBSCHED_BENCH_DOMAIN:-90}
for vendor in fastdds cyclonedds; do
  for n in "${counts[@]}"; do
    "$bin/fbsched-scheduler" --scenario "$scenario" --dds-vendor "$vendor" --dds-domain $domain > "$tmp/s.log" 2>&1 &
    sp=$!; pids+=("$sp")
    start=$(date +%s.%N)
    "$bin/fbsched-executor" --mode realtime --scenario "$scenario" --executors "$n" --duration "$secs" \
      --step 0.002 --dds-vendor "$vendor" --dds-domain $domain > "$tmp/e.log" 2>&1 || true
    end=$(date +%s.%N)
    read -r ut st < <(awk '{print $14, $15}' "/proc/$sp/stat")
    kill "$sp"; wait "$sp" 2>/dev/null || true
    cpu=$(awk -v u="$ut" -v s="$st" -v t="$tck" -v a="$start" -v b="$end" 'BEGIN{printf "%.0f%%", 100*(u+s)/t/(b-a)}')
    line=$(grep -h "@status stopped" "$tmp/e.log" | tail -n 1)
    reports=$(sed -n 's/.* \([0-9]*\) reports.*/\1/p' <<<"$line")
    missed=$(sed -n 's/.* \([0-9]*\) missed decisions.*/\1/p' <<<"$line")
    p50=$(sed -n 's/.*p50 \([0-9]*\) us.*/\1/p' <<<"$line")
    p99=$(sed -n 's/.*p99 \([0-9]*\) us.*/\1/p' <<<"$line")
    max=$(sed -n 's/.*max \([0-9]*\) us.*/\1/p' <<<"$line")
    rate=$(awk -v r="${reports:-0}" -v s="$secs" 'BEGIN{printf "%.0f", r/s}')
    printf "%-11s %6s %10s %9s %9s %9s %8s %14s\n" "$vendor" "$n" "$rate" "${p50:--}" "${p99:--}" "${max:--}" "${missed:--}" "$cpu"
  done
done
