#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Self-test of tests/support/netns.sh: hosts reach each other and nothing else; loss, delay,
# duplication, reordering and a partition do what they say; same-host traffic is untouched; the
# trap removes every namespace even when the test fails; without root it skips.
# usage: netns_test.sh SHIM   (the fbsched-netshim library)
set -u
here=$(cd "$(dirname "$0")" && pwd)
export NETNS_SHIM=$1
probe="/usr/bin/python3 $here/udp_probe.py"
source "$here/netns.sh"

# Without root: exit 77 and a SKIP line (run as nobody; needs util-linux setpriv).
if [ "$(id -u)" = 0 ] && command -v setpriv >/dev/null; then
  out=$(setpriv --reuid=65534 --regid=65534 --clear-groups bash -c "source '$here/netns.sh'; netns_init t" 2>&1)
  rc=$?
  [ $rc = 77 ] && [[ $out == SKIP:* ]] || { echo "FAIL: non-root did not skip: rc $rc: $out"; exit 1; }
  echo "ok: without root: $out"
fi

netns_init selftest
fail=0
check() { # NAME CONDITION...
  local name=$1; shift
  if "$@"; then echo "ok: $name"; else echo "FAIL: $name"; fail=1; fi
}
# measure FROM TO N GAP_MS -> the receiver's line
measure() {
  local from=$1 to=$2 n=$3 gap=$4 port=$((20000 + RANDOM % 20000)) addr
  addr=$(netns_addr "$to")
  netns_exec "$to" $probe recv "$addr" $port 2 > "$NETNS_STATE/m.out" &
  local rpid=$!
  sleep 0.3
  netns_exec "$from" $probe send "$addr" $port "$n" "$gap"
  wait $rpid
  cat "$NETNS_STATE/m.out"
}
field() { awk -v k="$1" '{ for (i = 1; i < NF; i++) if ($i == k) print $(i + 1) }' <<< "$2"; }
between() { awk -v x="$1" -v lo="$2" -v hi="$3" 'BEGIN { exit !(x >= lo && x <= hi) }'; }

netns_hosts robot edge ops
echo "hosts: robot $(netns_addr robot) edge $(netns_addr edge) ops $(netns_addr ops); netem: $NETNS_HAVE_NETEM"
check "isolated after setup" netns_assert_isolated
r=$(measure robot edge 500 0.5); echo "  clean: $r"
check "clean link delivers all 500" [ "$(field received "$r")" = 500 ]
r=$(measure ops robot 200 0.5)
check "ops reaches robot" [ "$(field received "$r")" = 200 ]

netns_impair robot loss=0.3
r=$(measure robot edge 2000 0.2); echo "  loss 0.3: $r"
check "30 % loss: 1300..1500 of 2000 arrive" between "$(field received "$r")" 1300 1500
r=$(measure edge robot 500 0.5)
check "loss is egress only: edge->robot all 500" [ "$(field received "$r")" = 500 ]

netns_impair robot delay=20
r=$(measure robot edge 200 1); echo "  delay 20 ms: $r"
check "20 ms delay: min one-way 19.5..40 ms" between "$(field delay_ms_min "$r")" 19.5 40
check "delay loses nothing" [ "$(field received "$r")" = 200 ]
r=$(measure robot robot 200 1); echo "  same host under delay: $r"
check "same-host traffic is not delayed (min < 5 ms)" between "$(field delay_ms_min "$r")" 0 5
r=$(measure edge robot 200 1)
check "delay is egress only (min < 5 ms)" between "$(field delay_ms_min "$r")" 0 5

netns_impair robot dup=0.5
r=$(measure robot edge 1000 0.3); echo "  dup 0.5: $r"
check "50 % duplication: 1400..1600 copies of 1000 unique" \
  between "$(field received "$r")" 1400 1600
check "duplicates are copies" [ "$(field unique "$r")" = 1000 ]

netns_impair robot delay=1 reorder=0.2 reorder_ms=5
r=$(measure robot edge 1000 0.2); echo "  reorder 0.2: $r"
check "20 % reordering: 100..300 late arrivals" between "$(field reordered "$r")" 100 300

netns_impair robot
netns_partition edge
r=$(measure robot edge 200 0.5); echo "  partitioned: $r"
check "partition: nothing reaches edge" [ "$(field received "$r")" = 0 ]
r=$(measure edge edge 100 0.5)
check "partition: edge still talks to itself" [ "$(field received "$r")" = 100 ]
netns_heal edge
r=$(measure robot edge 200 0.5); echo "  healed: $r"
check "healed: all 200 arrive" [ "$(field received "$r")" = 200 ]
netns_partition edge down
r=$(measure robot edge 100 0.5)
check "partition (link down): nothing arrives" [ "$(field received "$r")" = 0 ]
netns_heal edge
sleep 0.5
r=$(measure robot edge 100 0.5)
check "healed after link down: all 100 arrive" [ "$(field received "$r")" = 100 ]

netns_single box
netns_impair box loss=0.2
r=$(measure box box 2000 0.2); echo "  single namespace, lo loss 0.2: $r"
check "lo of a single namespace: 20 % loss (1500..1700 of 2000)" between "$(field received "$r")" 1500 1700
check "isolated at the end" netns_assert_isolated

# The trap removes everything, even when the script fails half-way.
inner_prefix=$(bash -c "source '$here/netns.sh'; netns_init trapcheck; netns_hosts a b; echo \$NETNS_PREFIX; false")
check "a failing user's namespaces are gone" [ -z "$(ip netns list | grep -- "^$inner_prefix-")" ]
inner_prefix=$(bash -c "source '$here/netns.sh'; netns_init trapcheck; netns_single a; echo \$NETNS_PREFIX; \
  ip netns exec \$(netns_ns a) sleep 60 & sleep 0.3; kill -TERM \$\$")
check "a killed user's namespaces and processes are gone" [ -z "$(ip netns list | grep -- "^$inner_prefix-")" ]
exit $fail
