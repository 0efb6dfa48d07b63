#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The distributed lockstep 4-s case study per vendor and mixed, against the
# vendors' raw listener round trips, all in one go (the machine is shared and
# noisy: compare within one run):
#   - ddsperf ping/pong in its default listener mode (Cyclone's raw round trip);
#   - fbsched_bench_raw_fastdds in listener mode (Fast DDS's raw round trip);
#   - fbsched-launch deploy/paper-{cyclonedds,fastdds,mixed}.yaml, REPEATS times each, per
#     transport (udp, and shm with TRANSPORTS="udp shm").
# The executor measures its own run: from the first virtual-time step to the
# end, after discovery and the start-up handshakes. Cost per exchange = that
# wall time / (plant + scheduler round trips).
# usage: tools/bench-distributed.sh [BUILD_DIR] [REPEATS]
#   FBSCHED_BENCH_DOMAIN: the DDS domain of every run, one after the other (default 90)
#   TRANSPORTS: "udp" (default) or "udp shm"
#   VARIANTS: "new" (default) or "old new": old runs with FBSCHED_INLINE_STEPS=0 and
#     FBSCHED_LOCKSTEP_SPIN_US=0 (every answer through a thread hand-off, as before)
set -euo pipefail
build=${1:-build/release}
repeats=${2:-3}
bin=$build/bin
src=$(cd "$(dirname "$0")/.." && pwd)
domain=${FBSCHED_BENCH_DOMAIN:-90}
transports=${TRANSPORTS:-udp}
tmp=$(mktemp -d)
set -m
pongs=()
cleanup() {
  local pid
  for pid in "${pongs[@]}"; do kill -KILL -- "-$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; done
  pongs=()
}
trap 'cleanup; rm -rf "$tmp"' EXIT
raw=$(find "$build" -type f -name fbsched_bench_raw_fastdds -perm -u+x | head -1)

echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'), cpu: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
inproc=$("$bin/bench_core" --benchmark_filter='BM_CaseStudy/ffs$' --benchmark_repetitions="$repeats" \
  --benchmark_report_aggregates_only=true 2>/dev/null | awk '/_median/{print $2, $3}' || true)
[ -z "$inproc" ] || echo "in-process (BM_CaseStudy/ffs median): $inproc"

# Raw listener round trips [us], medians; ddsperf prints half the round trip.
raw_rtts() {
  export CYCLONEDDS_URI="file://$src/deploy/dds/cyclonedds-loopback.xml"
  ddsperf -D 6 -i "$domain" pong >/dev/null 2>&1 &
  pongs+=($!)
  local dline
  dline=$(ddsperf -D 4 -i "$domain" ping size 64 2>/dev/null | grep ' 50% ' | tail -1 || true)
  cleanup
  unset CYCLONEDDS_URI
  cy_rtt=$(sed -nE 's/.* 50% ([0-9.]+)us.*/\1/p' <<<"$dline" | awk '{printf "%.1f", 2 * $1}')
  echo "raw cyclonedds listener (ddsperf, 2 x rtt/2): median ${cy_rtt:-?} us"
  if [[ -n "$raw" ]]; then
    "$raw" pong "$domain" 0 0 listener 2>/dev/null &
    pongs+=($!)
    local line
    line=$("$raw" ping "$domain" 5000 1000 listener 2>/dev/null | tail -1 || true)
    cleanup
    fa_rtt=$(sed -nE 's/.*median_us=([0-9.]+).*/\1/p' <<<"$line")
    echo "raw fastdds listener (fbsched_bench_raw_fastdds): median ${fa_rtt:-?} us"
  fi
}

raw_rtts
variants=${VARIANTS:-new}
for i in $(seq "$repeats"); do
 for t in $transports; do
  for d in paper-cyclonedds paper-fastdds paper-mixed; do
    for var in $variants; do
      out=$tmp/$d-$t-$var-$i
      envs=()
      [ "$var" = old ] && envs=(FBSCHED_INLINE_STEPS=0 FBSCHED_LOCKSTEP_SPIN_US=0)
      env "${envs[@]}" "$bin/fbsched-launch" "$src/deploy/$d.yaml" --domain "$domain" --transport "$t" --out "$out" \
        --quiet >/dev/null 2>"$tmp/launch.err" || { echo "$d $t $var run $i: failed: $(tail -1 "$tmp/launch.err")"; continue; }
      line=$(grep -h "@status stopped" "$out/logs/executor.log" | tail -n 1)
      # "done: 4.000 s virtual in 0.123 s wall (...), 2498 plant round trips, 200 scheduler round trips"
      awk -v d="$d" -v t="$t $var" -v i="$i" -v cy="${cy_rtt:-0}" -v fa="${fa_rtt:-0}" '{
        for (k = 1; k <= NF; ++k) {
          if ($k == "virtual" && $(k+1) == "in") { v = $(k-2); w = $(k+2) }
          if ($k == "plant") p = $(k-1)
          if ($k == "scheduler" && $(k+1) == "round") s = $(k-1)
        }
        ex = p + s; per = ex > 0 ? w / ex * 1e6 : 0
        rawv = d == "paper-cyclonedds" ? cy : (d == "paper-fastdds" ? fa : 0)
        printf "%s %s run %d: %.3f s wall, %.1fx real time, %d exchanges, %.1f us per exchange", d, t, i, w, v / w, ex, per
        if (rawv > 0) printf ", %.2fx the raw listener round trip", per / rawv
        printf "\n"
      }' <<<"${line#*done: }"
    done
  done
 done
done
raw_rtts
