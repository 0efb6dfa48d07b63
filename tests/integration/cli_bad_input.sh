#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Bad input to `fbsched`: each case must exit non-zero (not by a signal) with
# one line on stderr that names the file, the line and the key.
set -u
fbsched=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
paper="$src/deploy/scenarios/paper.yaml"

# case NAME EXPECTED_REGEX FBSCHED_ARGS...
check() {
  local name=$1 pattern=$2
  shift 2
  local err rc
  err=$(timeout 20 "$fbsched" "$@" 2>&1 >/dev/null)
  rc=$?
  local first
  first=$(printf '%s\n' "$err" | head -n 1)
  if [ "$rc" -eq 0 ] || [ "$rc" -ge 124 ]; then
    echo "FAIL $name: exit code $rc"; fail=1; return
  fi
  if ! printf '%s\n' "$first" | grep -Eq -- "$pattern"; then
    echo "FAIL $name: first line '$first' does not match /$pattern/"; fail=1; return
  fi
  echo "ok   $name (exit $rc): $first"
}

mutate() {  # mutate OUT SED_EXPR
  sed -e "$2" "$paper" > "$1"
}

mutate "$tmp/malformed.yaml" 's/^  - name: x$/  - name: [x/'
check malformed-yaml "malformed.yaml:[0-9]+:[0-9]+: malformed YAML" simulate "$tmp/malformed.yaml" --out "$tmp/o"

mutate "$tmp/negperiod.yaml" '0,/period: 0.003/s//period: -0.003/'
check negative-period "negperiod.yaml:[0-9]+:[0-9]+: tasks\[0\]\.period: period must be > 0" simulate "$tmp/negperiod.yaml" --out "$tmp/o"

mutate "$tmp/zeroperiod.yaml" '0,/period: 0.004/s//period: 0/'
check zero-period "zeroperiod.yaml:[0-9]+:[0-9]+: tasks\[1\]\.period: period must be > 0" simulate "$tmp/zeroperiod.yaml" --out "$tmp/o"

mutate "$tmp/uref.yaml" 's/u_ref: 0.85/u_ref: 1.5/'
check u-ref-range "uref.yaml:[0-9]+:[0-9]+: scheduler\.u_ref: U_R must lie in \(0, 1\]" simulate "$tmp/uref.yaml" --out "$tmp/o"

mutate "$tmp/policy.yaml" 's/policy: ffs /policy: fuzzy /'
check unknown-policy-yaml "policy.yaml:[0-9]+: scheduler\.policy: unknown policy 'fuzzy'" simulate "$tmp/policy.yaml" --out "$tmp/o"

check unknown-policy-cli "--policy: unknown policy 'nope' \(known: .*ffs.*\)" simulate "$paper" --policy nope --out "$tmp/o"

check missing-file "$tmp/none.yaml: cannot open scenario file" simulate "$tmp/none.yaml" --out "$tmp/o"

mutate "$tmp/key.yaml" 's/^duration: 4.0/durration: 4.0/'
check unknown-key "key.yaml:[0-9]+:[0-9]+: durration: unknown key" simulate "$tmp/key.yaml" --out "$tmp/o"

check bad-noise "--noise: 'abc' is not a number" simulate "$paper" --noise abc --out "$tmp/o"

check sweep-unknown-policy "--policies: unknown policy 'x'" sweep "$paper" --policies ideal,x --seeds 1

check sweep-bad-threshold "--threshold: -1 is outside" sweep "$paper" --policies ideal --seeds 1 --threshold -1

[ ! -e "$tmp/o" ] || { echo "FAIL: a rejected run wrote outputs"; fail=1; }
exit $fail
