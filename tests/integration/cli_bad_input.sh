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
check negative-period "negperiod.yaml:[0-9]+:[0-9]+: tasks\[0\]\.period: must be in \[1e-5 s, 1000 s\]" simulate "$tmp/negperiod.yaml" --out "$tmp/o"

mutate "$tmp/zeroperiod.yaml" '0,/period: 0.004/s//period: 0/'
check zero-period "zeroperiod.yaml:[0-9]+:[0-9]+: tasks\[1\]\.period: must be in \[1e-5 s, 1000 s\]" simulate "$tmp/zeroperiod.yaml" --out "$tmp/o"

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

# Issue 11: the cases an outside fuzzer found (accepted, then a hang, std::bad_alloc
# naming no key, or gigabytes written); each is now refused at its key within seconds.
check dev-zero "^fbsched( simulate)?: /dev/zero: scenario file is not a regular file" simulate /dev/zero --out "$tmp/o"
mkfifo "$tmp/fifo.yaml"
check fifo "fifo.yaml: scenario file is not a regular file" simulate "$tmp/fifo.yaml" --out "$tmp/o"
{ cat "$paper"; head -c 1100000 /dev/zero | tr '\0' '#'; echo; } > "$tmp/big.yaml"
check oversized "big.yaml: scenario file is too large \([0-9]+ bytes, at most 1024 KiB\)" simulate "$tmp/big.yaml" --out "$tmp/o"

mutate "$tmp/window.yaml" 's/window: 0.02 /window: 2e-32/'
check window-2e-32 "window.yaml:[0-9]+:[0-9]+: metrics\.window: must divide 1 s and be at least 0\.001 s, got 2e-32" simulate "$tmp/window.yaml" --out "$tmp/o"
mutate "$tmp/nsperiod.yaml" '0,/period: 0.003/s//period: 3e-9/'
check ns-period "nsperiod.yaml:[0-9]+:[0-9]+: tasks\[0\]\.period: must be in \[1e-5 s, 1000 s\], got 3e-09" simulate "$tmp/nsperiod.yaml" --out "$tmp/o"
mutate "$tmp/d65535.yaml" 's/^duration: 4.0/duration: 65535/'
check duration-65535 "d65535.yaml:[0-9]+:[0-9]+: duration: a run of 65535 s at metrics\.sample_period 0\.001 s has too many grid points" simulate "$tmp/d65535.yaml" --out "$tmp/o"
mutate "$tmp/d601446.yaml" 's/^duration: 4.0/duration: 601446.7/'
check duration-601446.7 "d601446.yaml:[0-9]+:[0-9]+: duration: must be in \(0, 86400\] seconds" simulate "$tmp/d601446.yaml" --out "$tmp/o"
mutate "$tmp/sp.yaml" 's/sample_period: 0.001 /sample_period: 1e-8 /'
check sample-period-1e-8 "sp.yaml:[0-9]+:[0-9]+: metrics\.sample_period: must be at least 1e-6 s" simulate "$tmp/sp.yaml" --out "$tmp/o"
# A long task name: 3 MB is over the file cap; 500 kB is refused at the name.
long_name() {  # long_name BYTES OUT
  head -c "$1" /dev/zero | tr '\0' n > "$tmp/n.txt"
  awk 'NR == FNR { n = $0; next } /^  - name: tau1$/ { print "  - name: " n; next } { print }' \
    "$tmp/n.txt" "$paper" > "$2"
}
long_name 3000000 "$tmp/name3M.yaml"
check task-name-3MB "name3M.yaml: scenario file is too large" simulate "$tmp/name3M.yaml" --out "$tmp/o"
long_name 500000 "$tmp/name.yaml"
check task-name-500kB "name.yaml:[0-9]+:[0-9]+: tasks\[0\]\.name: 'n{60}\.\.\.' \(500000 bytes\) is not a valid task name" simulate "$tmp/name.yaml" --out "$tmp/o"
# ... and the message stays short: no 500 kB of 'n' on stderr.
size=$(timeout 20 "$fbsched" simulate "$tmp/name.yaml" --out "$tmp/o" 2>&1 >/dev/null | wc -c)
if [ "$size" -gt 400 ]; then echo "FAIL task-name-500kB: $size bytes on stderr"; fail=1; else echo "ok   task-name-500kB: $size bytes on stderr"; fi

[ ! -e "$tmp/o" ] || { echo "FAIL: a rejected run wrote outputs"; fail=1; }
exit $fail
