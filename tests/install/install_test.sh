#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# usage: install_test.sh BUILD_DIR CONSUMER_SOURCE VERSION GENERATOR CXX
# Installs BUILD_DIR into a temporary prefix, then, with no FBSCHED_DATA_DIR and
# no source tree on any path: the installed fbsched answers --version and
# simulates the installed paper scenario; fbsched-fuzzy-table finds the installed
# design; the CMake package and fbsched.pc are there; an out-of-tree consumer
# builds with find_package(fbsched) and runs.
set -euo pipefail
build=$1 consumer=$2 version=$3 generator=$4 cxx=$5
unset FBSCHED_DATA_DIR
tmp=$(mktemp -d "${TMPDIR:-/tmp}/fbsched-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" > "$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
for f in bin/fbsched bin/fbsched-launch bin/fbsched-plant bin/fbsched-executor \
         bin/fbsched-scheduler bin/fbsched-logger bin/fbsched-fuzzy-table \
         include/fbsched/version.hpp include/fbsched/sim/simulate.hpp \
         include/fbsched/transport/transport.hpp \
         share/fbsched/data/fuzzy/paper.fll share/fbsched/data/fuzzy/paper-table2.txt \
         share/fbsched/deploy/scenarios/paper.yaml share/fbsched/deploy/paper-fastdds.yaml \
         share/fbsched/deploy/qos/fbsched-qos.yaml share/fbsched/deploy/dds/fastdds-loopback.xml \
         share/doc/fbsched/architecture.md; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
libdir=$(dirname "$(find "$prefix" -name fbschedConfig.cmake -print -quit)")
[ -f "$libdir/fbschedConfigVersion.cmake" ] || fail "no fbschedConfigVersion.cmake"
pc=$(find "$prefix" -name fbsched.pc -print -quit)
[ -n "$pc" ] || fail "no fbsched.pc"
if command -v pkg-config > /dev/null; then
  got=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --modversion fbsched)
  [ "$got" = "$version" ] || fail "pkg-config --modversion fbsched: '$got'"
  cflags=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags fbsched)
  inc=$(tr ' ' '\n' <<< "$cflags" | sed -n 's/^-I//p' | head -n1)
  [ -f "$inc/fbsched/version.hpp" ] || fail "pkg-config --cflags fbsched: $cflags"
fi
echo "installed into $prefix"

# The installed programs, run from elsewhere, find the installed data.
cd "$tmp"
"$prefix/bin/fbsched" --version | grep -qx "fbsched (fbsched) $version" || fail "fbsched --version"
"$prefix/bin/fbsched" simulate "$prefix/share/fbsched/deploy/scenarios/paper.yaml" --quiet \
  --out "$tmp/run" > "$tmp/simulate.log" 2>&1 || { cat "$tmp/simulate.log"; fail "fbsched simulate"; }
[ -s "$tmp/run/summary.json" ] || fail "fbsched simulate wrote no summary.json"
# 'paper' and ffs-online read share/fbsched/data/fuzzy/paper.fll through sched::data_dir().
"$prefix/bin/fbsched-fuzzy-table" paper --out "$tmp/table.txt" > "$tmp/table.log" 2>&1 ||
  { cat "$tmp/table.log"; fail "fbsched-fuzzy-table paper"; }
"$prefix/bin/fbsched" simulate "$prefix/share/fbsched/deploy/scenarios/paper.yaml" --quiet \
  --policy ffs-online --out "$tmp/run-online" > "$tmp/online.log" 2>&1 ||
  { cat "$tmp/online.log"; fail "fbsched simulate --policy ffs-online"; }
echo "installed fbsched ran: $(head -c 300 "$tmp/simulate.log" | tr '\n' ' ')"

# An out-of-tree consumer, with find_package(fbsched 0.2 CONFIG REQUIRED).
cmake -S "$consumer" -B "$tmp/consumer" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" > "$tmp/configure.log" 2>&1 ||
  { cat "$tmp/configure.log"; fail "consumer configure"; }
cmake --build "$tmp/consumer" > "$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; fail "consumer build"; }
out=$("$tmp/consumer/consumer" "$prefix/share/fbsched/deploy/scenarios/paper.yaml") ||
  fail "consumer run: $out"
echo "$out"
grep -qx "fbsched $version" <<< "$out" || fail "consumer: no version line"
grep -q "^simulated paper policy .* duration 4 invocations [1-9]" <<< "$out" || fail "consumer: no run"
grep -qx "participant vendor inproc domain 7" <<< "$out" || fail "consumer: no inproc participant"
echo "PASS"
