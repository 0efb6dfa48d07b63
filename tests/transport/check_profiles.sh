#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The vendors' own configuration variables are honoured, and the shipped files
# keep loopback only when named by them (docs/transport.md):
#   1. FASTRTPS_DEFAULT_PROFILES_FILE and FASTDDS_DEFAULT_PROFILES_FILE naming
#      deploy/dds/fastdds-loopback.xml, and CYCLONEDDS_URI naming
#      deploy/dds/cyclonedds-loopback.xml: a contract case passes under
#      check_loopback.sh (strace: loopback destinations only, no multicast join)
#      and the transport reports that it used the variable;
#   2. the same Fast DDS file without is_default_profile="true" gives a warning
#      and, in a private network namespace, a multicast join: so the marking is
#      what keeps loopback (skipped where unshare -rn is not permitted).
#   check_profiles.sh STRACE SOURCE_DIR BIN_DIR DOMAIN
set -u
strace_bin=$1 src=$2 bin=$3 domain=$4
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset FASTRTPS_DEFAULT_PROFILES_FILE FASTDDS_DEFAULT_PROFILES_FILE CYCLONEDDS_URI
fast_xml="$src/deploy/dds/fastdds-loopback.xml"
cyclone_xml="$src/deploy/dds/cyclonedds-loopback.xml"
fail=0
bad() { echo "FAIL $*"; fail=1; }

# traced NAME VENDOR EXPECTED_LOG VAR=VALUE
traced() {
  local name=$1 vendor=$2 want=$3 setting=$4
  env "$setting" FBSCHED_TEST_WRITER="$vendor" FBSCHED_TEST_READER="$vendor" \
    FBSCHED_TEST_DOMAIN="$domain" \
    "$here/check_loopback.sh" "$strace_bin" "$bin/fbsched_transport_contract_test" \
    "--gtest_filter=*KeyedInstances*" >"$tmp/$name.txt" 2>&1
  local rc=$?
  if [ $rc -ne 0 ]; then bad "$name: exit $rc"; tail -30 "$tmp/$name.txt"; return; fi
  grep -qF -- "$want" "$tmp/$name.txt" || { bad "$name: no '$want' in the output"; return; }
  echo "ok   $name: $(grep -m1 'check_loopback: PASS' "$tmp/$name.txt")"
}
traced fastrtps fastdds \
  "participant QoS from the default profile of FASTRTPS_DEFAULT_PROFILES_FILE=$fast_xml" \
  "FASTRTPS_DEFAULT_PROFILES_FILE=$fast_xml"
traced fastdds fastdds \
  "participant QoS from the default profile of FASTDDS_DEFAULT_PROFILES_FILE=$fast_xml" \
  "FASTDDS_DEFAULT_PROFILES_FILE=$fast_xml"
traced cyclonedds cyclonedds "configured by CYCLONEDDS_URI=file://$cyclone_xml" \
  "CYCLONEDDS_URI=file://$cyclone_xml"

# 2. Without the marking, Fast DDS's defaults apply: a warning, and a multicast join.
sed -e 's/ is_default_profile="true"//' "$fast_xml" >"$tmp/unmarked.xml"
grep -q is_default_profile "$tmp/unmarked.xml" && bad "could not unmark the profile"
if unshare -rn true 2>/dev/null; then
  # Private namespace: its own loopback, nothing reaches the host's interfaces.
  unshare -rn sh -c 'ip link set lo up 2>/dev/null; exec "$@"' sh \
    env FASTRTPS_DEFAULT_PROFILES_FILE="$tmp/unmarked.xml" \
    "$strace_bin" -f -qq -e trace=network -o "$tmp/unmarked.strace" \
    timeout -s INT 3 "$bin/fbsched-scheduler" --scenario "$src/deploy/scenarios/paper.yaml" \
    --dds-vendor fastdds --dds-domain "$domain" >"$tmp/unmarked.txt" 2>&1
  grep -qF "has no participant profile marked is_default_profile=\"true\"" "$tmp/unmarked.txt" ||
    { bad "unmarked: no warning:"; cat "$tmp/unmarked.txt"; }
  grep -qE 'IP_ADD_MEMBERSHIP' "$tmp/unmarked.strace" ||
    bad "unmarked: no multicast join seen, so the marked case proves nothing"
  [ $fail -eq 0 ] && echo "ok   unmarked: a warning and a multicast join (in a private netns)"
else
  echo "skip unmarked: unshare -rn is not permitted here"
fi
exit $fail
