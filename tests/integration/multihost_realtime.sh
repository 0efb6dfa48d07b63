#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 12: deploy/realtime.yaml on three namespaced hosts (tests/support/netns.sh), the
# scheduler's host cut off for 2 s; multihost_realtime.py runs and judges it. Skips (77)
# without root/netns.
# usage: multihost_realtime.sh BIN_DIR SOURCE_DIR VENDOR
set -u
bin=$1 src=$2 vendor=$3
source "$src/tests/support/netns.sh"
netns_init mhrt
netns_hosts robot edge ops
/usr/bin/python3 "$src/tests/integration/multihost_realtime.py" "$bin" "$src" "$vendor"
rc=$?
netns_assert_isolated || rc=1
exit $rc
