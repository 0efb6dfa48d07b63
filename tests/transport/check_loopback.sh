#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs a command under strace and fails unless every network destination it
# (and every child) used is loopback: connect/sendto/sendmsg/sendmmsg to
# 127.0.0.1 or ::1 only (AF_UNIX and netlink have no IP address and pass), and
# no multicast group joined.
#   check_loopback.sh STRACE COMMAND [ARGS...]
set -euo pipefail
strace_bin=$1
shift
log=$(mktemp "${TMPDIR:-/tmp}/fbsched-loopback.XXXXXX")
trap 'rm -f "$log"' EXIT

# LeakSanitizer cannot run under ptrace; only matters in the asan preset.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
set +e
"$strace_bin" -f -qq -e trace=network -o "$log" "$@"
status=$?
set -e
if [[ $status -ne 0 ]]; then
  echo "check_loopback: the traced command failed (exit $status)" >&2
  exit "$status"
fi

# Destinations: the address inside sendto/sendmsg/sendmmsg/connect calls.
# strace pads the pid to five columns, so a short pid is followed by spaces.
dest_lines=$(grep -E '(^|[0-9] +)(connect|sendto|sendmsg|sendmmsg)\(' "$log" || true)
addrs=$(grep -oE 'inet_addr\("[^"]+"\)|inet_pton\(AF_INET6, "[^"]+"' <<<"$dest_lines" \
        | sed -E 's/.*"([^"]+)".*/\1/' | sort | uniq -c || true)
echo "check_loopback: destination addresses (count address):"
echo "${addrs:-  (none)}"

bad=$(awk '{print $2}' <<<"$addrs" | grep -vE '^(127\.0\.0\.1|::1)$' | grep -v '^$' || true)
if [[ -n "$bad" ]]; then
  echo "check_loopback: FAIL: traffic to non-loopback destinations:" >&2
  echo "$bad" >&2
  grep -nE "$(sed 's/\./\\./g' <<<"$bad" | paste -sd'|')" "$log" | head -20 >&2
  exit 1
fi
if grep -qE 'IP_ADD_MEMBERSHIP|IPV6_ADD_MEMBERSHIP|IPV6_JOIN_GROUP' "$log"; then
  echo "check_loopback: FAIL: a multicast group was joined:" >&2
  grep -E 'IP_ADD_MEMBERSHIP|IPV6_ADD_MEMBERSHIP|IPV6_JOIN_GROUP' "$log" | head -5 >&2
  exit 1
fi
if ! grep -q '127.0.0.1' <<<"$addrs"; then
  echo "check_loopback: FAIL: no UDP traffic seen at all; the check proves nothing" >&2
  exit 1
fi
echo "check_loopback: PASS: all $(wc -l <<<"$dest_lines") traced sends/connects went to loopback"
