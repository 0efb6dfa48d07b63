#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The cost of DDS Security (docs/security.md), on against off, in one run (the
# machine is shared and noisy: compare within one run): the distributed
# lockstep 4-s case study per vendor and mixed (the executor's own timing, and
# the launcher's wall time), and the report/command round trip of
# fbsched_bench_transport_pingpong. Plain and secure runs alternate.
# usage: tools/bench-security.sh [BUILD_DIR] [REPEATS] [SAMPLES]
#   (build first: the components, fbsched, fbsched-launch and fbsched_bench_transport_pingpong)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
repeats=${2:-3}
samples=${3:-5000}
bin=$build/bin
tmp=$(mktemp -d)
set -m
pong=""
cleanup() {
  if [[ -n "$pong" ]]; then kill -KILL -- "-$pong" 2>/dev/null || true; wait "$pong" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
unset FBSCHED_DDS_SECURITY FBSCHED_DDS_VENDOR
pingpong=$(find "$build" -type f -name fbsched_bench_transport_pingpong -perm -u+x | head -1)
[[ -n "$pingpong" ]] || { echo "bench-security: fbsched_bench_transport_pingpong not built in $build" >&2; exit 2; }
echo "date: $(date -u '+%Y-%m-%d %H:%M UTC'), cpu: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"

# ---- Lockstep case study: plain, then secure, per deployment ----
for d in paper-fastdds paper-cyclonedds paper-mixed; do
  "$bin/fbsched" security init "$tmp/sec-$d" "$root/deploy/$d-secure.yaml" --quiet
  for i in $(seq "$repeats"); do
    for mode in plain secure; do
      args=("$root/deploy/$d.yaml" --domain 206)
      [[ $mode == secure ]] && args=("$root/deploy/$d-secure.yaml" --domain 207 --security-dir "$tmp/sec-$d")
      out=$tmp/run-$d-$mode-$i
      t0=$(date +%s.%N)
      "$bin/fbsched-launch" "${args[@]}" --out "$out" --quiet > /dev/null
      t1=$(date +%s.%N)
      line=$(grep -h "@status stopped" "$out/logs/executor.log" | tail -n 1)
      printf '%s %s run %d: launcher %.2f s; executor %s\n' "$d" "$mode" "$i" \
        "$(echo "$t1 - $t0" | bc)" "${line#*done: }"
    done
  done
done

# ---- Round trip: identities that may write the benchmark's topics ----
sec=$tmp/sec-bench
"$bin/fbsched" security init "$sec" "$root/deploy/paper-fastdds-secure.yaml" \
  --monitor ping:fastdds --monitor pong:cyclonedds --quiet
for id in ping pong; do
  d=$sec/identities/$id
  sed -i 's|<subscribe>|<publish><topics><topic>fbsched/bench/*</topic></topics></publish>\n        <subscribe>|' "$d/permissions.xml"
  openssl smime -sign -text -in "$d/permissions.xml" -signer "$sec/ca/ca_cert.pem" \
    -inkey "$sec/ca/ca_key.pem" -out "$d/permissions.p7s"
done
for pair in fastdds:fastdds cyclonedds:cyclonedds fastdds:cyclonedds; do
  pv=${pair%%:*} qv=${pair##*:}
  for i in $(seq "$repeats"); do
    for mode in plain secure; do
      penv=() qenv=()
      if [[ $mode == secure ]]; then
        penv=(FBSCHED_DDS_SECURITY="$sec/identities/ping")
        qenv=(FBSCHED_DDS_SECURITY="$sec/identities/pong")
      fi
      env "${qenv[@]}" "$pingpong" --mode pong --dds-vendor "$qv" --dds-domain 208 > /dev/null 2>&1 &
      pong=$!
      r=$(env "${penv[@]}" "$pingpong" --mode ping --dds-vendor "$pv" --dds-domain 208 \
            --samples "$samples" --warmup 500 2>/dev/null | grep '^fbsched' || echo "failed")
      kill -KILL -- "-$pong" 2>/dev/null || true
      wait "$pong" 2>/dev/null || true
      pong=""
      echo "round trip $pv->$qv $mode run $i: $r"
    done
  done
done
