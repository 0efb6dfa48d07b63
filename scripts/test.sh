#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the dependencies, builds with the CI preset (warnings are errors)
# and runs the whole test suite. This is the README's test command and what
# .ci/run executes.
#   scripts/test.sh [CTEST_ARGS...]   arguments go to the ci stage's ctest.
# Then the sanitizer stage (docs/reliability.md): a clang ASan + UBSan build
# (preset `sanitize`) of the unit, node and launcher tests and of the libFuzzer
# targets, which run for 10 s each. FBSCHED_SANITIZE=0 skips it (a quicker
# local run); CI runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/prelude.sh
cmake --preset ci
cmake --build --preset ci -j2
ctest --preset ci "$@"

if [ "${FBSCHED_SANITIZE:-1}" = 1 ]; then
  start=$(date +%s)
  cmake --preset sanitize
  # Only what the stage runs: the gtest executables of labels unit, node and launch
  # (and what launch_tests starts), and the fuzz targets.
  cmake --build --preset sanitize -j2 --target fbsched_unit_tests fbsched_config_tests \
    fbsched_node_tests launch_tests fbsched_fuzz_targets
  ctest --preset sanitize
  echo "test.sh: sanitizer stage took $(( $(date +%s) - start )) s"
fi
