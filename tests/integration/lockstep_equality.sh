#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 5: a distributed lockstep run (fbsched-launch DEPLOYMENT) writes the
# same bytes as `fbsched simulate` for the same scenario, policy and seed (all
# but the provenance member of summary.json: same_outputs.sh, docs/outputs.md).
# usage: lockstep_equality.sh BIN_DIR SOURCE_DIR DEPLOYMENT POLICY NOISE DOMAIN [TRANSPORT]
#   TRANSPORT: udp (default) or shm (fbsched-launch --transport shm: iox-roudi for Cyclone)
set -u
bin=$1 src=$2 deployment=$3 policy=$4 noise=$5 domain=$6 transport=${7:-udp}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The launcher reaps its components on every path; `timeout -s KILL` bounds a
# hung launcher, and PR_SET_PDEATHSIG then takes the components with it.
timeout -s KILL 150 "$bin/fbsched-launch" "$src/deploy/$deployment.yaml" --domain "$domain" \
  --out "$tmp/dist" --set policy="$policy" --set noise="$noise" --transport "$transport" \
  --quiet > "$tmp/launch.out" 2>&1
rc=$?
if [ $rc -ne 0 ]; then
  echo "FAIL: fbsched-launch exited $rc"; cat "$tmp/launch.out"
  for f in "$tmp"/dist/logs/*.log; do echo "== $f"; tail -n 20 "$f"; done
  exit 1
fi
"$bin/fbsched" simulate "$src/deploy/scenarios/paper.yaml" --policy "$policy" --noise "$noise" \
  --out "$tmp/ref" --quiet || { echo "FAIL: fbsched simulate"; exit 1; }
fail=0
"$(dirname "$0")/same_outputs.sh" "$tmp/ref" "$tmp/dist" || fail=1
grep -E "mean tracking error" "$tmp/launch.out"
exit $fail
