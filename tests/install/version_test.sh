#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# usage: version_test.sh VERSION PROGRAM...
# Each program's --version exits 0 and prints "<name> (fbsched) VERSION", the
# commit and both DDS vendors' lines.
set -u
version=$1
shift
fail=0
for exe in "$@"; do
  name=$(basename "$exe")
  out=$("$exe" --version 2>&1)
  rc=$?
  if [ $rc -ne 0 ]; then
    echo "FAIL $name --version: exit $rc: $out"; fail=1; continue
  fi
  first=$(printf '%s\n' "$out" | head -n1)
  if [ "$first" != "$name (fbsched) $version" ]; then
    echo "FAIL $name --version: first line '$first'"; fail=1; continue
  fi
  for key in "commit: " "Fast DDS: " "Cyclone DDS: "; do
    if ! printf '%s\n' "$out" | grep -q "^$key."; then
      echo "FAIL $name --version: no '$key' line in: $out"; fail=1
    fi
  done
  echo "ok $name: $(printf '%s' "$out" | tr '\n' ';')"
done
exit $fail
