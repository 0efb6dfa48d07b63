#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 11, point 3: lockstep under random packet loss. The whole paper deployment runs in one
# network namespace that has only its own lo (tests/support/netns.sh, netns_single), once per
# loss rate given, each run's outputs compared with `fbsched simulate` (same_outputs.sh); every
# datagram on that lo, DDS discovery, data, heartbeats and acknowledgements alike, is dropped
# with probability LOSS (a cBPF filter). Prints, per rate, the executor's own wall time (the
# `done:` line: lockstep run with the traces sent) and the launcher's, and their ratio to the
# first rate's. With MAX_RATIO (optional, LOSS:RATIO,...) a rate whose executor wall time is more
# than RATIO times the first one's fails. Exits 77 (skip) without root/netns.
# usage: lockstep_loss.sh BIN_DIR SOURCE_DIR DEPLOYMENT DOMAIN LOSS... [-- LOSS:MAX_RATIO...]
set -u
bin=$1 src=$2 deployment=$3 domain=$4
shift 4
losses=() limits=()
while [ $# -gt 0 ]; do
  [ "$1" = -- ] && { shift; limits=("$@"); break; }
  losses+=("$1")
  shift
done
source "$src/tests/support/netns.sh"
netns_init faults
tmp=$(mktemp -d)
netns_on_exit "rm -rf '$tmp'"
netns_single box
"$bin/fbsched" simulate "$src/deploy/scenarios/paper.yaml" --policy ffs --noise 0.1 \
  --out "$tmp/ref" --quiet || { echo "FAIL: fbsched simulate"; exit 1; }
fail=0 first=
for loss in "${losses[@]}"; do
  netns_impair box loss="$loss" || { echo "FAIL: netns_impair loss=$loss"; exit 1; }
  out="$tmp/run-$loss"
  t0=$(date +%s.%N)
  netns_exec box timeout -s KILL 170 "$bin/fbsched-launch" "$src/deploy/$deployment.yaml" \
    --domain "$domain" --out "$out" --set policy=ffs --set noise=0.1 --quiet > "$tmp/launch-$loss.out" 2>&1
  rc=$?
  launch=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  done_line=$(grep -h -o 'done: .*' "$out/logs/executor.log" 2>/dev/null | tail -n 1)
  # "done: 4.000 s virtual in 0.123 s wall (0.150 s with the traces sent), ..."
  wall=$(sed -n 's/.*(\([0-9.]*\) s with the traces sent).*/\1/p' <<<"$done_line")
  if [ $rc -ne 0 ] || [ -z "$wall" ]; then
    echo "FAIL: loss $loss: fbsched-launch exited $rc after $launch s"
    cat "$tmp/launch-$loss.out"
    for f in "$out"/logs/*.log; do echo "== $f"; tail -n 15 "$f"; done
    fail=1
    continue
  fi
  [ -n "$first" ] || first=$wall
  ratio=$(awk -v a="$wall" -v b="$first" 'BEGIN { printf "%.1f", a / b }')
  echo "loss $loss: $deployment executor $wall s (${ratio}x the first rate), launcher $launch s"
  "$src/tests/integration/same_outputs.sh" "$tmp/ref" "$out" || { echo "FAIL: loss $loss: outputs differ"; fail=1; }
  for lim in "${limits[@]}"; do
    [ "${lim%%:*}" = "$loss" ] || continue
    awk -v r="$ratio" -v m="${lim#*:}" 'BEGIN { exit !(r <= m) }' ||
      { echo "FAIL: loss $loss took ${ratio}x the first rate's wall time (at most ${lim#*:}x)"; fail=1; }
  done
done
netns_assert_isolated || fail=1
exit $fail
