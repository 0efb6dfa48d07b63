#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 13's real-time acceptance, in full (about 25 minutes; not part of CI, whose
# dist.realtime_honest.* tests run each condition once): on each vendor, the real-time paper run
#   - with 2 competing busy loops, 10 runs: each tracks within 2x lockstep or ends degraded;
#   - under 1 %, 5 % and 10 % packet loss in a network namespace, 10 runs each: the same;
#   - with a plant that starts late (delayed, or stopped for 1 s), 10 runs: the same;
#   - as the machine is (idle, if it is), 20 runs: each valid run within 1.5x lockstep, degraded
#     runs counted separately (REQUIRE_VALID=1 makes them fail: for a machine known to be idle);
#   - with a destabilising PID, 2 runs: each ends diverged.
# Every run is in a network namespace of its own (root needed). The figures of docs/realtime.md
# come from this script's output.
#   scripts/realtime-acceptance.sh [BUILD_DIR]   (default build/ci)
set -u
cd "$(dirname "$0")/.."
bin=${1:-build/ci}/bin
[ -x "$bin/fbsched-launch" ] || { echo "no $bin/fbsched-launch: build first (cmake --build --preset ci)"; exit 2; }
export FBSCHED_DATA_DIR=$PWD/data
t=tests/integration/realtime_honest.sh
fail=0
log=$(mktemp)
run() {  # LABEL ARGS...
  local label=$1
  shift
  echo "=== $label"
  "$t" "$bin" "$PWD" 185 "$@" > "$log" 2>&1
  local rc=$?
  grep -E '^(run |summary|load|lockstep|started|packet|FAIL|SKIP)' "$log"
  [ $rc -eq 0 ] || { fail=1; echo "FAILED (exit $rc), the log: $log"; log=$(mktemp); }
}
for vendor in fastdds cyclonedds; do
  run "$vendor: 2 busy loops" "$vendor" 10 2 busy 2
  for p in 0.01 0.05 0.10; do run "$vendor: loss $p" "$vendor" 10 2 loss "$p"; done
  run "$vendor: late plant" "$vendor" 10 2 late-plant
  run "$vendor: as the machine is" "$vendor" 20 1.5 idle
  run "$vendor: destabilising PID" "$vendor" 2 2 unstable
done
[ $fail -eq 0 ] && rm -f "$log"
echo "realtime-acceptance: $([ $fail -eq 0 ] && echo PASS || echo FAIL)"
exit $fail
