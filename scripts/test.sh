#!/usr/bin/env bash
# Installs the dependencies, builds with the CI preset (warnings are errors)
# and runs the whole test suite. This is the README's test command and what
# .ci/run executes.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$(id -u)" -eq 0 ]; then
  scripts/install-deps.sh
else
  echo "test.sh: not root, assuming the dependencies are installed (scripts/install-deps.sh)"
fi
export CCACHE_DIR=${CCACHE_DIR:-$PWD/build/.ccache}
cmake --preset ci
cmake --build --preset ci -j2
# Fast DDS leaves shared-memory segments behind when a participant dies;
# the loopback profiles turn SHM off, this only cleans what a crash left.
ctest --preset ci "$@"
