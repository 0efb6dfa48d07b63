#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 11, Deliver 5: every write is checked. A full disk (a file that is a
# symlink to /dev/full: ENOSPC) or a file-size limit (`ulimit -f` with SIGXFSZ
# ignored, as a shell does: EFBIG) is an error that names the file, with a
# non-zero exit, never a run that exits 0 with its files cut short.
# usage: full_disk.sh BIN_DIR SOURCE_DIR                    fbsched simulate, sweep, fuzzy-table
#        full_disk.sh BIN_DIR SOURCE_DIR DEPLOYMENT DOMAIN   the logger under fbsched-launch
set -u
bin=$1 src=$2 deployment=${3:-} domain=${4:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scenario="$src/deploy/scenarios/paper.yaml"
fail=0
n=0

# expect NAME EXPECTED_MESSAGE COMMAND...: COMMAND exits 1 and prints EXPECTED_MESSAGE.
# expect_re: the same with an extended regular expression.
expect() { expect_with -F "$@"; }
expect_re() { expect_with -E "$@"; }
expect_with() {
  local how=$1 name=$2 message=$3
  shift 3
  n=$((n + 1))
  "$@" > "$tmp/out.$n" 2>&1
  local rc=$?
  if [ $rc -ne 1 ]; then
    echo "FAIL: $name: exit $rc, expected 1"; tail -n 5 "$tmp/out.$n"; fail=1
  elif ! grep -q "$how" -- "$message" "$tmp/out.$n"; then
    echo "FAIL: $name: no '$message' in:"; tail -n 5 "$tmp/out.$n"; fail=1
  else
    echo "ok: $name: $(grep "$how" -- "$message" "$tmp/out.$n" | head -n 1)"
  fi
}

# A directory whose FILE is on a full disk. summary.json is written beside itself as
# summary.json.part and renamed into place (docs/outputs.md), so that is the file that meets the
# full disk; the error still names summary.json.
full() {
  rm -rf "$tmp/$1"
  mkdir -p "$tmp/$1"
  local f=$2
  [ "$f" = summary.json ] && f=summary.json.part
  ln -s /dev/full "$tmp/$1/$f"
}

# COMMAND with a file-size limit of KiB kilobytes; SIGXFSZ ignored turns the kill into EFBIG.
limited() {
  local kib=$1
  shift
  (trap '' XFSZ; ulimit -f "$kib"; exec "$@")
}

if [ -z "$deployment" ]; then
  for f in trajectory.csv jobs.csv summary.json; do
    full "sim-$f" "$f"
    expect "simulate, $f full" "$tmp/sim-$f/$f: cannot write: No space left on device" \
      "$bin/fbsched" simulate "$scenario" --out "$tmp/sim-$f" --quiet
  done
  # The composed run's logger writes the files.
  full composed events.csv
  expect "simulate --composed, events.csv full" \
    "$tmp/composed/events.csv: cannot write: No space left on device" \
    "$bin/fbsched" simulate "$scenario" --composed --out "$tmp/composed" --quiet
  # The traces are written as the run goes; jobs.csv (386 kB) grows fastest: a 100 KiB limit
  # cuts it first.
  expect "simulate, 100 KiB file-size limit" "$tmp/limit/jobs.csv: cannot write: File too large" \
    limited 100 "$bin/fbsched" simulate "$scenario" --out "$tmp/limit" --quiet
  expect "sweep --out /dev/full" "/dev/full: cannot write: No space left on device" \
    "$bin/fbsched" sweep "$scenario" --policies open --noise 0 --seeds 1 --out /dev/full
  expect "fuzzy-table --out /dev/full" "/dev/full: cannot write look-up table file: No space left on device" \
    "$bin/fbsched" fuzzy-table paper --out /dev/full
  full fuzzy fuzzy-table.csv
  expect "fuzzy-table --csv, fuzzy-table.csv full" \
    "$tmp/fuzzy/fuzzy-table.csv: cannot write: No space left on device" \
    "$bin/fbsched" fuzzy-table paper --csv "$tmp/fuzzy"
else
  # A 1 s run: trajectory.csv is 73 kB, the logs a few kB.
  launch=("$bin/fbsched-launch" "$src/deploy/$deployment.yaml" --domain "$domain" --set duration=1 --quiet)
  full launch-full summary.json
  expect "fbsched-launch $deployment, summary.json full" \
    "$tmp/launch-full/summary.json: cannot write: No space left on device" \
    timeout -s KILL 100 "${launch[@]}" --out "$tmp/launch-full"
  # The logger writes each trace as its samples arrive: trajectory.csv or jobs.csv (the two
  # that outgrow 40 KiB) meets the limit first, depending on the order of arrival.
  expect_re "fbsched-launch $deployment, 40 KiB file-size limit" \
    "$tmp/launch-limit/(trajectory|jobs)\\.csv: cannot write: File too large" \
    limited 40 timeout -s KILL 100 "${launch[@]}" --out "$tmp/launch-limit"
  # The launcher names the component that failed.
  for i in 1 2; do
    grep -q "component 'logger'" "$tmp/out.$i" || { echo "FAIL: the launcher does not name the logger"; fail=1; }
  done
fi
exit $fail
