#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The long fuzz runs of docs/reliability.md: each libFuzzer target of the
# `sanitize` build in turn, one at a time, at low priority, for RUNS executions
# (default 10^7) or SECONDS (default 4 h) per target, whichever comes first.
# Logs, new corpus entries and any crash go to build/sanitize/fuzz-long/<target>/.
#   scripts/fuzz-long.sh [RUNS [SECONDS [TARGET...]]]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-10000000}
seconds=${2:-14400}
shift $(( $# > 2 ? 2 : $# ))
bin=build/sanitize/bin
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scenario fuzz_deployment fuzz_qos fuzz_design fuzz_command
                                   fuzz_cdr_fastdds fuzz_cdr_cyclonedds)
for t in "${targets[@]}"; do
  [ -x "$bin/$t" ] || { echo "fuzz-long: $bin/$t not built (cmake --preset sanitize)"; exit 1; }
  corpus=tests/fuzz/corpus/$t
  case $t in fuzz_cdr_*) corpus=tests/fuzz/corpus/cdr ;; esac
  out=build/sanitize/fuzz-long/$t
  mkdir -p "$out/new" "$out/artifacts"
  echo "fuzz-long: $t ($runs runs or $seconds s) -> $out/log"
  start=$(date +%s)
  rc=0
  LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp ASAN_OPTIONS=${ASAN_OPTIONS:-new_delete_type_mismatch=0:malloc_context_size=0:max_malloc_fill_size=0:quarantine_size_mb=4} \
    nice -n 19 "$bin/$t" -runs="$runs" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$out/artifacts/" \
    "$out/new" "$corpus" >"$out/log" 2>&1 || rc=$?
  echo "fuzz-long: $t exit $rc after $(( $(date +%s) - start )) s: $(grep -E 'stat::number_of_executed_units|stat::average_exec_per_sec' "$out/log" | tr '\n' ' ')"
done
