#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs every Debian (bookworm) package fbsched needs. Idempotent; run as root.
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev libyaml-cpp-dev libgtest-dev libgmock-dev libbenchmark-dev
  libfuzzylite-dev
  libfastrtps-dev libfastcdr-dev fastddsgen
  cyclonedds-dev cyclonedds-tools
  python3 python3-matplotlib python3-numpy python3-yaml
  iproute2 strace procps gdb
  clang-format clang-tidy
  libcli11-dev nlohmann-json3-dev libssl-dev openssl python3-yaml
  pybind11-dev python3-dev python3-jsonschema
  clang libclang-rt-14-dev
  dpkg-dev debootstrap
  iceoryx fastdds-tools
)
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps.sh: must run as root (apt-get install)" >&2
  exit 1
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps.sh: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install-deps.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
