#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 12: a lockstep deployment on three hosts (network namespaces: robot runs plant and
# executor, edge the scheduler, ops the logger; tests/support/netns.sh), one
# `fbsched-launch DEPLOYMENT --host NAME` per host, writes the same bytes as `fbsched simulate`.
# IMPAIRMENT: clean | lossy (5 ms one-way delay and 10 % loss on every host's link) |
# jumbled (1 ms delay with 1 ms jitter, 5 % duplication and 10 % reordering on every host's link) |
# partition (the scheduler's host cut off for 2 s once the run is under way, then healed).
# Prints the wall time of each host's launcher. Exits 77 (skip) without root/netns.
# usage: multihost_lockstep.sh BIN_DIR SOURCE_DIR DEPLOYMENT POLICY NOISE DOMAIN IMPAIRMENT SHIM
set -u
bin=$1 src=$2 deployment=$3 policy=$4 noise=$5 domain=$6 impairment=$7
export NETNS_SHIM=$8
source "$src/tests/support/netns.sh"
netns_init multihost
tmp=$(mktemp -d)
netns_on_exit "rm -rf '$tmp'"
netns_hosts robot edge ops
case $impairment in
  clean | partition) ;;
  lossy) for h in robot edge ops; do netns_impair $h delay=5 loss=0.1 || exit 1; done ;;
  jumbled) for h in robot edge ops; do netns_impair $h delay=1 jitter=1 dup=0.05 reorder=0.1 || exit 1; done ;;
  *) echo "unknown impairment $impairment"; exit 2 ;;
esac
sets=(--set "policy=$policy" --set "noise=$noise" --set "robot_address=$(netns_addr robot)"
  --set "edge_address=$(netns_addr edge)" --set "ops_address=$(netns_addr ops)")
# Discovery across an impaired link may be slow on a loaded machine; the outputs are still exact.
[ "$impairment" != clean ] && sets+=(--set peer_timeout=60)
# Across a partition the executor keeps waiting for its command: lockstep resumes exactly.
# Paced at real time (4 s of wall), so that the cut falls inside the run.
[ "$impairment" = partition ] &&
  sets+=(--set scheduler_timeout=30 --set on_scheduler_loss=wait --set executor_speed=1)
declare -A pid t0
for h in ops edge robot; do
  t0[$h]=$(date +%s.%N)
  netns_exec $h timeout -s KILL 170 "$bin/fbsched-launch" "$src/deploy/$deployment.yaml" \
    --host $h --domain "$domain" --out "$tmp/dist" "${sets[@]}" --quiet > "$tmp/$h.out" 2>&1 &
  pid[$h]=$!
done
if [ "$impairment" = partition ]; then
  # Cut the scheduler's host off once the executor has passed virtual t = 1 s.
  for _ in $(seq 600); do
    grep -qE '^@status running ([1-9]|[0-9]{2,})\.' "$tmp/dist/logs/executor.log" 2>/dev/null && break
    sleep 0.05
  done
  at=$(grep -E '^@status running' "$tmp/dist/logs/executor.log" | tail -n 1 | awk '{print $3}')
  netns_partition edge
  echo "partition: edge cut off at executor virtual t = ${at:-?} s"
  sleep 2
  netns_heal edge
  echo "partition: healed after 2 s"
fi
fail=0
for h in robot edge ops; do
  wait "${pid[$h]}"
  rc=$?
  wall=$(awk -v a="${t0[$h]}" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  echo "wall: host $h launcher ended after $wall s (exit $rc)"
  if [ $rc -ne 0 ]; then
    echo "FAIL: fbsched-launch --host $h exited $rc"; cat "$tmp/$h.out"; fail=1
  fi
done
if [ $fail -ne 0 ]; then
  for f in "$tmp"/dist/logs/*.log; do echo "== $f"; tail -n 15 "$f"; done
  exit 1
fi
"$bin/fbsched" simulate "$src/deploy/scenarios/paper.yaml" --policy "$policy" --noise "$noise" \
  --out "$tmp/ref" --quiet || { echo "FAIL: fbsched simulate"; exit 1; }
"$src/tests/integration/same_outputs.sh" "$tmp/ref" "$tmp/dist" || fail=1
grep -E "mean tracking error" "$tmp/ops.out"
# The whole run's status reached the scheduler-only host.
grep -q "all 3 components stopped" "$tmp/dist/logs/watch@edge.log" ||
  { echo "FAIL: watch@edge did not see the run end"; cat "$tmp/dist/logs/watch@edge.log"; fail=1; }
# Each host used its generated configuration, bound to its own address.
for h in robot edge ops; do
  grep -q "<NetworkInterface address=\"$(netns_addr $h)\"/>" "$tmp/dist/dds/$h.cyclonedds.xml" ||
    { echo "FAIL: $h's Cyclone configuration"; fail=1; }
done
netns_assert_isolated || fail=1
exit $fail
