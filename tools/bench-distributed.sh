#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Wall time of the distributed lockstep 4-s case study per vendor and mixed,
# against the in-process run, all in one go (the machine is shared and noisy:
# compare within one run). The executor measures its own run: from the first
# virtual-time step to the end, after discovery and the start-up handshakes.
# usage: tools/bench-distributed.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
build=${1:-build/release}
repeats=${2:-3}
bin=$build/bin
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'), cpu: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores"
inproc=$("$bin/bench_core" --benchmark_filter='BM_CaseStudy/ffs$' --benchmark_repetitions="$repeats" \
  --benchmark_report_aggregates_only=true 2>/dev/null | awk '/_median/{print $2, $3}')
echo "in-process (BM_CaseStudy/ffs median): $inproc"
domain=60
for d in paper-fastdds paper-cyclonedds paper-mixed; do
  for i in $(seq "$repeats"); do
    "$bin/fbsched-launch" "$src/deploy/$d.yaml" --domain $domain --out "$tmp/$d-$i" --quiet > /dev/null
    line=$(grep -h "@status stopped" "$tmp/$d-$i/logs/executor.log" | tail -n 1)
    echo "$d run $i: ${line#*done: }"
    domain=$((domain + 1))
  done
done
