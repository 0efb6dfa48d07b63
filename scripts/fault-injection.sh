#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Issue 11's fault injection at length: KILLS (default 30) random SIGKILLs per
# component on each shipped lockstep deployment, with the checks of the ctest
# dist.fault_injection.* (tests/integration/fault_injection.py). Prints the
# counts of complete, partial and empty outputs per deployment (docs/reliability.md).
# usage: scripts/fault-injection.sh [BUILD_DIR [KILLS [DOMAIN]]]
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$src/build/ci}
kills=${2:-30}
domain=${3:-85}
export FBSCHED_DATA_DIR=$src/data
log=$(mktemp /tmp/fbsched-fault-injection.XXXXXX)
trap 'rm -f "$log"' EXIT
rc=0
for d in paper-fastdds paper-cyclonedds paper-mixed; do
  nice -n 19 /usr/bin/python3 "$src/tests/integration/fault_injection.py" "$build/bin" "$src" "$d" "$domain" \
    "$kills" > "$log" 2>&1 || { rc=1; tail -20 "$log"; }
  grep -E '^(fault injection|paper-|  scheduler|EMPTY)' "$log" || true
done
exit $rc
