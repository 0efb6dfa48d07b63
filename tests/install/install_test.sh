#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# usage: install_test.sh BUILD_DIR CONSUMER_SOURCE VERSION GENERATOR CXX PLUGIN_SOURCE
#                        IN_TREE_PLUGIN DDS_DOMAIN PYTHON
# Installs BUILD_DIR into a temporary prefix, then, with no FBSCHED_DATA_DIR and
# no source tree on any path: the installed fbsched answers --version and
# simulates the installed paper scenario; fbsched-fuzzy-table finds the installed
# design; the CMake package and fbsched.pc are there; an out-of-tree consumer
# builds with find_package(fbsched) and runs. Then (docs/plugins.md) the policy
# plug-in of examples/policy-plugin builds out of tree with find_package, and its
# policy drives the installed `fbsched simulate` (--policy-plugin and the
# scenario's policy: {plugin: ...}), the installed Python module, and a
# distributed lockstep run (fbsched-launch, mixed vendors, on DDS_DOMAIN).
set -euo pipefail
build=$1 consumer=$2 version=$3 generator=$4 cxx=$5 plugin_src=$6 intree_plugin=$7 domain=$8
python=$9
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
         share/fbsched/data/schemas/summary.schema.json share/fbsched/data/schemas/scenario.schema.json \
         share/fbsched/data/schemas/deployment.schema.json \
         share/fbsched/deploy/scenarios/paper.yaml share/fbsched/deploy/paper-fastdds.yaml \
         share/fbsched/deploy/qos/fbsched-qos.yaml share/fbsched/deploy/dds/fastdds-loopback.xml \
         share/doc/fbsched/architecture.md include/fbsched/plugin/policy_plugin.hpp \
         include/fbsched/sched/policy.hpp lib/python3/dist-packages/fbsched/__init__.py; do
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
# The installed schema describes what the installed program writes.
if /usr/bin/python3 -c 'import jsonschema' 2> /dev/null; then
  /usr/bin/python3 -m jsonschema -i "$tmp/run/summary.json" \
    "$prefix/share/fbsched/data/schemas/summary.schema.json" ||
    fail "summary.json does not validate against the installed summary.schema.json"
fi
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

# ---- A policy plug-in, built out of tree against the installed package ----
cmake -S "$plugin_src" -B "$tmp/plugin" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" > "$tmp/plugin-configure.log" 2>&1 ||
  { cat "$tmp/plugin-configure.log"; fail "policy plug-in configure"; }
cmake --build "$tmp/plugin" > "$tmp/plugin-build.log" 2>&1 ||
  { cat "$tmp/plugin-build.log"; fail "policy plug-in build"; }
plugin=$tmp/plugin/libload_ratio_policy.so
[ -f "$plugin" ] || fail "policy plug-in: no $plugin"
paper=$prefix/share/fbsched/deploy/scenarios/paper.yaml
# The same scenario naming the plug-in in its scheduler block.
sed -e "s|^  policy: ffs.*|  policy: {plugin: $plugin}|" \
    -e "s|design: ../../data/|design: $prefix/share/fbsched/data/|" "$paper" > "$tmp/plugin.yaml"
grep -q "policy: {plugin: $plugin}" "$tmp/plugin.yaml" || fail "no plug-in in $tmp/plugin.yaml"
run_plugin() {  # OUT ARGS...: the installed fbsched simulate, which must succeed
  local out=$1; shift
  "$prefix/bin/fbsched" simulate "$@" --quiet --out "$out" > "$out.log" 2>&1 ||
    { cat "$out.log"; fail "fbsched simulate $*"; }
  grep -q '"policy": "load-ratio"' "$out/summary.json" || fail "$out: policy is not load-ratio"
}
same_files() {  # A B WHAT: the traces byte for byte, summary.json up to its provenance
  for f in trajectory.csv scheduler.csv periods.csv utilisation.csv jobs.csv; do
    cmp -s "$1/$f" "$2/$f" || { diff "$1/$f" "$2/$f" | head -n 5; fail "$3: $f differs"; }
  done
  # provenance (scenario file, its hash, timestamps) is the one member equal runs do not share.
  cmp -s <(sed '/^  "provenance": {$/,$d' "$1/summary.json") <(sed '/^  "provenance": {$/,$d' "$2/summary.json") ||
    { diff "$1/summary.json" "$2/summary.json" | head -n 5; fail "$3: summary.json differs"; }
}
run_plugin "$tmp/p-flag" "$paper" --policy-plugin "$plugin"
run_plugin "$tmp/p-yaml" "$tmp/plugin.yaml"
same_files "$tmp/p-flag" "$tmp/p-yaml" "--policy-plugin against policy: {plugin}"
# The same bytes as the example built in the tree, whose decisions plugin.* checks against its law.
run_plugin "$tmp/p-tree" "$paper" --policy-plugin "$intree_plugin"
same_files "$tmp/p-flag" "$tmp/p-tree" "out-of-tree against in-tree plug-in"
if cmp -s "$tmp/run/scheduler.csv" "$tmp/p-flag/scheduler.csv"; then fail "the plug-in run is the ffs run"; fi
if "$prefix/bin/fbsched" simulate "$paper" --policy-plugin "$tmp/nonexistent.so" > "$tmp/bad.log" 2>&1; then
  fail "a missing plug-in exits 0"
fi
[ "$(cat "$tmp/bad.log")" = "fbsched simulate: $tmp/nonexistent.so: no such policy plug-in file" ] ||
  fail "missing plug-in: $(cat "$tmp/bad.log")"
echo "plug-in load-ratio: simulate by flag, by scenario and in-tree agree byte for byte"

# The installed Python module, found through PYTHONPATH: the plug-in's law, exactly, on its
# full-precision decisions, and the same numbers as the CSV the installed fbsched wrote.
PYTHONPATH=$prefix/lib/python3/dist-packages "$python" - "$prefix" "$paper" "$plugin" \
  "$tmp/p-flag/scheduler.csv" <<'PY' || fail "installed Python module"
import csv, sys
prefix, paper, plugin, written = sys.argv[1:5]
import fbsched
assert fbsched.__file__.startswith(prefix), fbsched.__file__
run = fbsched.simulate(paper, policy_plugin=plugin)
s = run.scheduler
assert run.summary["policy"] == "load-ratio" and len(s["seq"]) == 200, run
h = [0.003, 0.004]
for k in range(200):
    eta = min(max(s["u_measured"][k] / 0.85, 0.5), 1.5)
    h = [min(0.007, eta * p) for p in h]
    assert [s["h_tau1"][k], s["h_tau2"][k]] == h, (k, h)
with open(written, newline="") as f:
    rows = list(csv.DictReader(f))
assert len(rows) == 200, len(rows)
for k, r in enumerate(rows):
    for c in ("u_measured", "h_tau1", "h_tau2"):
        x = s[c][k]
        assert r[c] == "%.10g" % x or float(r[c]) == x, (k, c, r[c], x)
print("python: fbsched", fbsched.__version__, "from", fbsched.__file__, "ran", run)
PY

# A distributed lockstep run with the plug-in: every process reads it from the scenario.
cat > "$tmp/deploy.yaml" <<DEPLOY
name: plugin-mixed
vendor: fastdds
domain: $domain
run:
  scenario: plugin.yaml
  duration: 1.0
out: dist
timeout: 120
processes:
  - {name: logger, component: logger, args: [--out, "\${out}"], vendor: cyclonedds}
  - {name: plant, component: plant}
  - {name: scheduler, component: scheduler, until: stop, vendor: cyclonedds}
  - {name: executor, component: executor}
DEPLOY
timeout -s KILL 150 "$prefix/bin/fbsched-launch" "$tmp/deploy.yaml" --out "$tmp/dist" --quiet \
  > "$tmp/launch.log" 2>&1 || {
  cat "$tmp/launch.log"; for f in "$tmp"/dist/logs/*.log; do echo "== $f"; tail -n 20 "$f"; done
  fail "fbsched-launch with the plug-in"; }
# fbsched simulate has no --duration: the same scenario, 1 s long.
sed "s|^duration: .*|duration: 1.0|" "$tmp/plugin.yaml" > "$tmp/plugin-1s.yaml"
run_plugin "$tmp/p-1s" "$tmp/plugin-1s.yaml"
grep -q '"policy": "load-ratio"' "$tmp/dist/summary.json" || fail "distributed: policy is not load-ratio"
same_files "$tmp/p-1s" "$tmp/dist" "distributed against simulate"
echo "plug-in load-ratio: the distributed run (fastdds + cyclonedds) equals simulate byte for byte"
echo "PASS"
