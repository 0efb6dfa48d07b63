#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the dependencies, builds with the CI preset (warnings are errors)
# and runs the whole test suite. This is the README's test command and what
# .ci/run executes.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/prelude.sh
cmake --preset ci
cmake --build --preset ci -j2
ctest --preset ci "$@"
