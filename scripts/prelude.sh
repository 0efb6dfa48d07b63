# SPDX-License-Identifier: Apache-2.0
# Sourced by the README's commands: installs the dependencies when run as
# root (as on a fresh machine), and keeps ccache's cache inside the build tree.
# Expects the current directory to be the repository's top level.
if [ "$(id -u)" -eq 0 ]; then
  scripts/install-deps.sh
else
  echo "$(basename "$0"): not root, assuming the dependencies are installed (scripts/install-deps.sh)"
fi
export CCACHE_DIR=${CCACHE_DIR:-$PWD/build/.ccache}
