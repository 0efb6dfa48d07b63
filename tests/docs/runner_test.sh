#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# usage: runner_test.sh PYTHON SOURCE_DIR BUILD_DIR
# The docs runner itself, on fixtures/: good.md passes (its blocks see the scratch
# tree, build/<preset> and PATH; marked blocks are skipped; a background process
# does not outlive its block); each block of bad.md fails (exit, missing program,
# timeout); unmarked.md's marker errors and a non-preset build/ path fail before
# anything runs.
set -euo pipefail
py=$1 src=$2 build=$3
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*" >&2; exit 1; }
run() { "$py" "$here/docs_test.py" run "$src" "$build" "$here/fixtures/$1.md" 2>&1; }

out=$(run good) || { echo "$out"; fail "good.md did not pass"; }
echo "$out"
grep -q "good.md:24: not run: a fixture of a marked block" <<< "$out" || fail "marked block not reported"
grep -q "good.md: 4/4 shell blocks ran, 1 marked not-run" <<< "$out" || fail "good.md counts"

if out=$(run bad); then echo "$out"; fail "bad.md passed"; fi
echo "$out"
grep -q "FAIL .*bad.md:3: exit 1" <<< "$out" || fail "a failing block not reported"
grep -q "FAIL .*bad.md:7: exit 2" <<< "$out" || fail "a missing program not reported"
grep -q "no-such-program': No such file" <<< "$out" || fail "no output of the failing block"
grep -q "FAIL .*bad.md:12: timed out after 2 s" <<< "$out" || fail "a timeout not reported"
grep -q "bad.md: 0/3 shell blocks ran" <<< "$out" || fail "bad.md counts"

if out=$(run unmarked); then echo "$out"; fail "unmarked.md passed"; fi
echo "$out"
grep -q "unmarked.md:3: unlabelled block that looks like shell" <<< "$out" || fail "unlabelled command block"
grep -q "unmarked.md:8: <!-- not-run: --> without a reason" <<< "$out" || fail "empty reason"
grep -q "unmarked.md:12: build/lead is no preset.s build directory" <<< "$out" || fail "non-preset path in prose"
grep -c "no preset.s build directory" <<< "$out" | grep -qx 1 || fail "a preset path or a placeholder reported"
echo PASS
