#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 13: a run that stops tracking (a PID whose gain has the wrong sign)
# ends as diverged, in process, composed and distributed: exit 4, "valid": false
# in summary.json, and the same bytes everywhere up to where it stopped.
# usage: diverged.sh BIN_DIR SOURCE_DIR [DEPLOYMENT DOMAIN]   (no deployment: in process and composed)
set -u
bin=$1 src=$2 deployment=${3:-} domain=${4:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed 's/^pid: {K: 0.96,/pid: {K: -0.96,/; s/^name: paper/name: unstable/' \
  "$src/deploy/scenarios/paper.yaml" > "$tmp/unstable.yaml"
grep -q "K: -0.96" "$tmp/unstable.yaml" || { echo "FAIL: could not destabilise the PID"; exit 1; }
fail=0
expect_exit() {  # NAME EXPECTED ACTUAL
  if [ "$3" -eq "$2" ]; then echo "exit $3: $1"; else echo "FAIL: $1 exited $3, expected $2"; fail=1; fi
}
timeout -s KILL 60 "$bin/fbsched" simulate "$tmp/unstable.yaml" --policy ffs --noise 0.1 --seed 1 --out "$tmp/ref" > "$tmp/ref.out" 2>&1
expect_exit "fbsched simulate" 4 $?
grep -q "NOT VALID (diverged): diverged at t = " "$tmp/ref.out" || {
  echo "FAIL: the results table does not say it diverged"; cat "$tmp/ref.out"; fail=1; }
grep -q '"valid": false' "$tmp/ref/summary.json" || { echo "FAIL: summary.json not marked invalid"; fail=1; }
grep -q '"kind": "diverged"' "$tmp/ref/summary.json" || { echo "FAIL: no diverged verdict"; fail=1; }
if [ -z "$deployment" ]; then
  timeout -s KILL 60 "$bin/fbsched" simulate "$tmp/unstable.yaml" --policy ffs --noise 0.1 --seed 1 --out "$tmp/other" --composed \
    > "$tmp/other.out" 2>&1
  expect_exit "fbsched simulate --composed" 4 $?
else
  sed "s|^  scenario: scenarios/paper.yaml|  scenario: $tmp/unstable.yaml|" "$src/deploy/$deployment.yaml" \
    > "$tmp/deployment.yaml"
  grep -q "$tmp/unstable.yaml" "$tmp/deployment.yaml" || { echo "FAIL: no scenario line"; exit 1; }
  # The launcher reaps its components on every path; `timeout -s KILL` bounds a hung launcher.
  (cd "$src/deploy" && timeout -s KILL 150 "$bin/fbsched-launch" "$tmp/deployment.yaml" \
    --domain "$domain" --out "$tmp/other" --quiet) > "$tmp/other.out" 2>&1
  rc=$?
  expect_exit "fbsched-launch" 4 $rc
  [ $rc -eq 4 ] || { cat "$tmp/other.out"; for f in "$tmp"/other/logs/*.log; do echo "== $f"; tail -n 8 "$f"; done; }
fi
# summary.json is compared up to its provenance (docs/outputs.md), the traces whole.
for f in summary.json; do
  sed '/^  "provenance": /,$d' "$tmp/ref/$f" > "$tmp/ref-$f"; sed '/^  "provenance": /,$d' "$tmp/other/$f" > "$tmp/other-$f"
  if cmp -s "$tmp/ref-$f" "$tmp/other-$f"; then echo "same bytes up to provenance: $f"; else
    echo "FAIL: $f differs"; diff "$tmp/ref-$f" "$tmp/other-$f" | head -n 5; fail=1; fi
done
for f in trajectory.csv scheduler.csv periods.csv utilisation.csv jobs.csv; do
  if cmp -s "$tmp/ref/$f" "$tmp/other/$f"; then
    echo "same bytes: $f ($(wc -c < "$tmp/ref/$f") bytes)"
  else
    echo "FAIL: $f differs"; diff "$tmp/ref/$f" "$tmp/other/$f" | head -n 5; fail=1
  fi
done
grep -h "diverged at" "$tmp/ref.out" | head -n 1
exit $fail
