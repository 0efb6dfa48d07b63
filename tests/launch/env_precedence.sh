#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The vendor and domain of every process under fbsched-launch, as in ROS 2: the
# flag (--dds-vendor, --domain), then the environment (FBSCHED_DDS_VENDOR,
# FBSCHED_DDS_DOMAIN; a process's env: beats the launcher's), then the
# deployment (the process's vendor:, the top-level vendor: and domain:), then the
# build default. Checked with --dry-run, then with one real run whose processes
# must report the vendor and domain they used. Bad values: one line, non-zero.
#   env_precedence.sh BIN_DIR SOURCE_DIR DOMAIN DEFAULT_VENDOR
set -u
bin=$1 src=$2 domain=$3 default_vendor=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset FBSCHED_DDS_VENDOR FBSCHED_DDS_DOMAIN
mixed="$src/deploy/paper-mixed.yaml"  # plant, executor fastdds; logger, scheduler cyclonedds; domain 21
fail=0
bad() { echo "FAIL $*"; fail=1; }

# dry ENV... -- ARGS...: the --dry-run output of the launcher under ENV
dry() {
  local envs=()
  while [ "$1" != "--" ]; do envs+=("$1"); shift; done
  shift
  env "${envs[@]}" "$bin/fbsched-launch" "$@" --dry-run --out "$tmp/out" 2>&1
}
# expect NAME OUTPUT PROCESS VENDOR VENDOR_FROM DOMAIN DOMAIN_FROM
expect() {
  local name=$1 out=$2 p=$3 v=$4 vf=$5 d=$6 df=$7
  local line="# $p: vendor $v (from $vf), domain $d (from $df),"
  grep -qF -- "$line" <<<"$out" || { bad "$name: no line '$line' in:"; echo "$out"; return; }
  # ... and the command line passes exactly that on.
  # (then the run id, and for an executor the schedulers it obeys: issue 10)
  grep -E -- "fbsched-[a-z]+ .*--dds-vendor $v --dds-domain $d --id $p --run-id r[0-9a-f]{12}( --scheduler-id [a-z,]+)?\$" <<<"$out" >/dev/null ||
    { bad "$name: $p's command line does not pass --dds-vendor $v --dds-domain $d"; echo "$out"; }
}

out=$(dry -- "$mixed")
for p in plant executor; do expect deployment "$out" $p fastdds deployment 21 deployment; done
for p in logger scheduler; do expect deployment "$out" $p cyclonedds deployment 21 deployment; done

out=$(dry FBSCHED_DDS_VENDOR=cyclonedds FBSCHED_DDS_DOMAIN=$((domain + 1)) -- "$mixed")
for p in plant executor logger scheduler; do
  expect environment "$out" $p cyclonedds FBSCHED_DDS_VENDOR $((domain + 1)) FBSCHED_DDS_DOMAIN
done

out=$(dry FBSCHED_DDS_VENDOR=cyclonedds FBSCHED_DDS_DOMAIN=$((domain + 1)) -- "$mixed" \
      --dds-vendor fastdds --domain=$((domain + 2)))
for p in plant executor logger scheduler; do
  expect flag "$out" $p fastdds --dds-vendor $((domain + 2)) --domain
done

# An empty variable counts as unset.
out=$(dry FBSCHED_DDS_VENDOR= FBSCHED_DDS_DOMAIN= -- "$mixed")
expect empty-env "$out" scheduler cyclonedds deployment 21 deployment

# Nothing named: the build default and domain 0; a process's env: beats the launcher's.
cat >"$tmp/plain.yaml" <<YAML
run: {scenario: $src/deploy/scenarios/paper.yaml}
processes:
  - {name: plant, component: plant}
  - {name: scheduler, component: scheduler, vendor: cyclonedds, until: stop}
  - {name: logger, component: logger, args: [--out, x], env: {FBSCHED_DDS_VENDOR: cyclonedds, FBSCHED_DDS_DOMAIN: "$domain"}}
YAML
out=$(dry -- "$tmp/plain.yaml")
expect default "$out" plant "$default_vendor" default 0 default
expect default "$out" scheduler cyclonedds deployment 0 default
expect process-env "$out" logger cyclonedds FBSCHED_DDS_VENDOR "$domain" FBSCHED_DDS_DOMAIN
out=$(dry FBSCHED_DDS_VENDOR=fastdds -- "$tmp/plain.yaml")
expect launcher-env "$out" scheduler fastdds FBSCHED_DDS_VENDOR 0 default
expect process-env "$out" logger cyclonedds FBSCHED_DDS_VENDOR "$domain" FBSCHED_DDS_DOMAIN

# Bad values: one line naming the variable (besides the transport's log lines), non-zero;
# nothing started.
# oneline NAME PATTERN COMMAND...
oneline() {
  local name=$1 pattern=$2
  shift 2
  local err rc
  err=$("$@" 2>&1 >/dev/null)
  rc=$?
  err=$(grep -v '^\[fbsched.transport\] ' <<<"$err")  # the transport's log lines are not errors
  [ $rc -ne 0 ] && [ $rc -lt 124 ] || bad "$name: exit $rc"
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || bad "$name: not one line: $err"
  grep -qE -- "$pattern" <<<"$err" || bad "$name: '$err' does not match /$pattern/"
}
oneline launcher-vendor "^fbsched-launch: environment: FBSCHED_DDS_VENDOR: unknown vendor 'rti' \(available: fastdds, cyclonedds\)$" \
  env FBSCHED_DDS_VENDOR=rti "$bin/fbsched-launch" "$mixed" --dry-run
oneline launcher-domain "^fbsched-launch: environment: FBSCHED_DDS_DOMAIN: '300' is not a domain id in 0..232$" \
  env FBSCHED_DDS_DOMAIN=300 "$bin/fbsched-launch" "$mixed" --dry-run
sed -e 's/FBSCHED_DDS_DOMAIN: "[0-9]*"/FBSCHED_DDS_DOMAIN: "x"/' "$tmp/plain.yaml" >"$tmp/bad-env.yaml"
oneline process-env-domain "bad-env.yaml:5:[0-9]+: .*'x' is not a domain id in 0..232" \
  "$bin/fbsched-launch" "$tmp/bad-env.yaml" --dry-run
oneline component-vendor "^fbsched-scheduler: unknown or unavailable DDS vendor 'rti' \(from FBSCHED_DDS_VENDOR\)" \
  env FBSCHED_DDS_VENDOR=rti timeout 20 "$bin/fbsched-scheduler" --scenario "$src/deploy/scenarios/paper.yaml"
oneline component-domain "^fbsched-scheduler: FBSCHED_DDS_DOMAIN: bad DDS domain id 'abc'" \
  env FBSCHED_DDS_DOMAIN=abc timeout 20 "$bin/fbsched-scheduler" --scenario "$src/deploy/scenarios/paper.yaml"

# One real run of the mixed deployment with the environment set: every process
# uses cyclonedds on $domain, as each one's log shows, and the run succeeds.
FBSCHED_DDS_VENDOR=cyclonedds FBSCHED_DDS_DOMAIN=$domain timeout -s INT 90 \
  "$bin/fbsched-launch" "$mixed" --out "$tmp/run" --set duration=0.5 --quiet >"$tmp/run.txt" 2>&1
rc=$?
[ $rc -eq 0 ] || { bad "real run: exit $rc"; cat "$tmp/run.txt"; }
for p in plant executor logger scheduler; do
  log="$tmp/run/logs/$p.log"
  grep -qF "DDS vendor: cyclonedds (from --dds-vendor)" "$log" 2>/dev/null ||
    { bad "real run: $p did not use cyclonedds:"; cat "$log"; }
  grep -qF "DDS domain: $domain (from --dds-domain)" "$log" 2>/dev/null ||
    bad "real run: $p did not use domain $domain"
done
[ -s "$tmp/run/summary.json" ] || bad "real run: no summary.json"

[ $fail -eq 0 ] && echo "ok: flag > environment > deployment > default, for vendor and domain"
exit $fail
