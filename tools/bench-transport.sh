#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Round-trip latency of a ~64-byte report/command ping-pong on loopback:
#   - through fbsched's transport API, for all four vendor pairs;
#   - raw Fast DDS (same types, QoS and loopback profile, no fbsched layer);
#   - Cyclone's ddsperf ping/pong (with fbsched's loopback CYCLONEDDS_URI).
# All in one run, so the ratios compare like with like on this noisy machine.
#
#   tools/bench-transport.sh [BUILD_DIR] [SAMPLES]
#   (build first: cmake --build BUILD_DIR --target fbsched_bench_transport_pingpong fbsched_bench_raw_fastdds)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/transport}
samples=${2:-20000}
domain=${FBSCHED_BENCH_DOMAIN:-90}

find_bin() {
  local f
  f=$(find "$build" -type f -name "$1" -perm -u+x | head -1)
  [[ -n "$f" ]] || { echo "bench-transport: $1 not built in $build" >&2; exit 2; }
  echo "$f"
}
fb=$(find_bin fbsched_bench_transport_pingpong)
raw=$(find_bin fbsched_bench_raw_fastdds 2>/dev/null || true)

# Loopback only, always (BRIEF §6): ddsperf gets fbsched's Cyclone configuration.
export CYCLONEDDS_URI="file://$root/deploy/dds/cyclonedds-loopback.xml"
unset FASTRTPS_DEFAULT_PROFILES_FILE FBSCHED_DDS_VENDOR

# Each pong runs in its own process group and is killed by that group's id.
set -m
pongs=()
cleanup() {
  local pid
  for pid in "${pongs[@]}"; do kill -KILL -- "-$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; done
  pongs=()
}
trap cleanup EXIT

out=$(mktemp)
run_pair() {  # ping-vendor pong-vendor
  "$fb" --mode pong --dds-vendor "$2" --dds-domain "$domain" 2>/dev/null &
  pongs+=($!)
  local line
  line=$("$fb" --mode ping --dds-vendor "$1" --dds-domain "$domain" --samples "$samples" 2>/dev/null | tail -1)
  cleanup
  echo "fbsched $1->$2 $line" | tee -a "$out"
}

echo "# $(date -u +%Y-%m-%dT%H:%MZ) $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, samples=$samples"
for ping_vendor in fastdds cyclonedds; do
  for pong_vendor in fastdds cyclonedds; do run_pair "$ping_vendor" "$pong_vendor"; done
done

if [[ -n "$raw" ]]; then
  "$raw" pong "$domain" 2>/dev/null &
  pongs+=($!)
  line=$("$raw" ping "$domain" "$samples" 2>/dev/null | tail -1)
  cleanup
  echo "raw fastdds->fastdds $line" | tee -a "$out"
fi

ddsperf_run() {  # trigger mode: listener (ddsperf's default) or waitset (as fbsched's API waits)
  ddsperf -D 8 -i "$domain" pong "$1" >/dev/null 2>&1 &
  pongs+=($!)
  # ddsperf prints per-second latency lines: "... size 64 mean Xus min .. 50% Yus 90% .. 99% Zus ...",
  # where the values are half the round trip (RTT/2). Take the last full second.
  local dline half50 half99
  dline=$(ddsperf -D 5 -i "$domain" ping size 64 "$1" 2>/dev/null | grep ' 50% ' | tail -1 || true)
  cleanup
  half50=$(sed -nE 's/.* 50% ([0-9.]+)us.*/\1/p' <<<"$dline")
  half99=$(sed -nE 's/.* 99% ([0-9.]+)us.*/\1/p' <<<"$dline")
  if [[ -n "$half50" ]]; then
    echo "ddsperf-$1 cyclonedds->cyclonedds rtt/2 median_us=$half50 p99_us=$half99 (raw line: ${dline#*] })"
    awk -v m="$1" -v a="$half50" -v b="$half99" \
      'BEGIN{printf "ddsperf-%s cyclonedds->cyclonedds median_us=%.1f p99_us=%.1f (2 x rtt/2)\n", m, 2*a, 2*b}' | tee -a "$out"
  fi
}
if command -v ddsperf >/dev/null; then
  ddsperf_run listener
  ddsperf_run waitset
fi

# Ratios against the raw round trip of the same vendor.
awk '
  /^fbsched fastdds->fastdds/        { split($0, a, "median_us="); split(a[2], b, " "); ff = b[1]; split($0, c, "p99_us="); ff99 = c[2] + 0 }
  /^fbsched cyclonedds->cyclonedds/  { split($0, a, "median_us="); split(a[2], b, " "); cc = b[1]; split($0, c, "p99_us="); cc99 = c[2] + 0 }
  /^raw fastdds/                     { split($0, a, "median_us="); split(a[2], b, " "); rf = b[1]; split($0, c, "p99_us="); rf99 = c[2] + 0 }
  /^ddsperf-listener.*\(2 x rtt\/2\)/ { split($0, a, "median_us="); split(a[2], b, " "); rc = b[1]; split($0, c, "p99_us="); rc99 = c[2] + 0 }
  /^ddsperf-waitset.*\(2 x rtt\/2\)/  { split($0, a, "median_us="); split(a[2], b, " "); rw = b[1]; split($0, c, "p99_us="); rw99 = c[2] + 0 }
  END {
    if (ff && rf) printf "ratio fbsched/raw fastdds: median %.2f, p99 %.2f\n", ff / rf, ff99 / rf99
    if (cc && rc) printf "ratio fbsched/ddsperf-listener cyclonedds: median %.2f, p99 %.2f\n", cc / rc, cc99 / rc99
    if (cc && rw) printf "ratio fbsched/ddsperf-waitset cyclonedds: median %.2f, p99 %.2f\n", cc / rw, cc99 / rw99
  }' "$out"
rm -f "$out"
