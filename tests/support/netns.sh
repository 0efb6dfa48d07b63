# SPDX-License-Identifier: Apache-2.0
# shellcheck shell=bash
# tests/support/netns.sh: network namespaces as hosts, for fbsched's multi-host, loss, delay and
# partition tests (docs/multi-host.md). Source it from a bash test:
#
#   source "$SRC/tests/support/netns.sh"
#   netns_init faults                 # skip (exit 77) without root/netns; a trap removes everything
#   netns_hosts robot edge ops        # 3 namespaces on one bridge: 10.231.0.1, .2, .3 (eth0)
#   netns_impair edge delay=5 loss=0.1  # edge's egress: 5 ms one-way, 10 % loss
#   netns_exec robot fbsched-launch ... &   # run a command inside a host
#   netns_partition edge; sleep 2; netns_heal edge
#
# or, for single-host loss tests, one namespace with nothing but its own lo:
#
#   netns_init rt; netns_single box; netns_impair box loss=0.2; netns_exec box CMD
#
# Functions (HOST is the short name given to netns_hosts/netns_single):
#   netns_require              exit 77 (ctest SKIP_RETURN_CODE) with a "SKIP: ..." line unless root,
#                              ip, tc, namespaces and veth work here. netns_init calls it.
#   netns_init OWNER           OWNER names the helper/test; every namespace is called
#                              fbs-OWNER-PID-HOST. Installs the cleanup trap (EXIT; INT and TERM exit
#                              130/143, which runs it). A caller with its own EXIT trap calls
#                              netns_cleanup from it, or registers work with netns_on_exit.
#   netns_on_exit CMD          run CMD (eval) in netns_cleanup, before the namespaces go.
#   netns_hosts HOST...        one namespace per host plus a bridge namespace (PREFIX-br) holding a
#                              Linux bridge; each host gets a veth pair, eth0 in the host, its peer
#                              on the bridge, address $NETNS_SUBNET.(i+1)/24 in argument order, and
#                              its own lo up. The hosts have no route to anything else.
#   netns_single HOST          one namespace with only its lo (up, 127.0.0.1); impairments apply to
#                              that lo.
#   netns_ns HOST / netns_addr HOST / netns_dev HOST   the namespace name, IPv4 address, impaired device
#   netns_exec HOST CMD...     run CMD inside HOST (ip netns exec), with the shim's variables when
#                              HOST has shim impairments (LD_PRELOAD reaches its children too).
#   netns_env HOST             print HOST's shim variables, one KEY=VALUE a line.
#   netns_impair HOST [loss=P] [delay=MS] [jitter=MS] [dup=P] [reorder=P] [reorder_ms=MS]
#                              impair what HOST sends to other hosts (its egress; for netns_single,
#                              what goes over its lo). P are probabilities 0..1. Loss is a cBPF
#                              random-drop filter on the device (clsact egress): it applies at once,
#                              to running processes too. Delay, jitter, duplication and reordering
#                              use netem when the kernel has it (checked at run time, in a probe
#                              namespace), otherwise the LD_PRELOAD shim fbsched-netshim
#                              ($NETNS_SHIM, tests/support/netshim.c), which applies to processes
#                              started by netns_exec AFTER the call. Traffic between processes of the
#                              same host is never impaired. A later call replaces the earlier one.
#   netns_partition HOST       cut HOST off: a drop-all filter on eth0, both directions (processes
#                              see silence, as with a pulled cable); netns_partition HOST down
#                              sets the link down instead (sends then fail with ENETUNREACH).
#   netns_heal HOST            undo netns_partition.
#   netns_assert_isolated      fail unless the host's (root namespace's) interfaces are exactly as
#                              at netns_init and every host namespace holds only lo and eth0.
#   netns_cleanup              kill every process left in our namespaces (by the pids the kernel
#                              lists in them, TERM then KILL), delete the namespaces, remove state.
# Exported so child processes (python tests) can call the functions again in a fresh bash:
#   NETNS_PREFIX, NETNS_STATE (state dir), NETNS_SUBNET, NETNS_SHIM, NETNS_HAVE_NETEM.
# Never touches the root namespace's interfaces or its lo: every device is created inside a
# namespace (the veth pair is created in the bridge namespace with its peer in the host's), and
# every tc/ip command that changes something runs with -n NAMESPACE.

: "${NETNS_SUBNET:=10.231.0}"
: "${NETNS_SHIM:=}"

netns_skip() {
  echo "SKIP: $*"
  exit 77
}

netns_require() {
  [ "$(id -u)" = 0 ] || netns_skip "network-namespace tests need root (ip netns); run ctest as root"
  command -v ip >/dev/null || netns_skip "iproute2 'ip' not found"
  command -v tc >/dev/null || netns_skip "iproute2 'tc' not found"
  local probe="fbs-probe-$$-$RANDOM"
  ip netns add "$probe" 2>/dev/null || netns_skip "cannot create a network namespace (ip netns add)"
  if ! ip -n "$probe" link add fbsprobe0 type veth peer name fbsprobe1 2>/dev/null; then
    ip netns del "$probe"
    netns_skip "no veth support in this kernel"
  fi
  # netem, probed on the probe namespace's own lo (never the host's).
  if [ -z "${NETNS_HAVE_NETEM:-}" ]; then
    if ip -n "$probe" link set lo up && tc -n "$probe" qdisc add dev lo root netem delay 1ms 2>/dev/null; then
      NETNS_HAVE_NETEM=1
    else
      NETNS_HAVE_NETEM=0
    fi
  fi
  ip netns del "$probe"
  export NETNS_HAVE_NETEM
}

netns_init() {
  local owner=${1:?netns_init OWNER}
  netns_require
  export NETNS_PREFIX="fbs-$owner-$$"
  NETNS_STATE=$(mktemp -d "${TMPDIR:-/tmp}/$NETNS_PREFIX.XXXX")
  export NETNS_STATE NETNS_SUBNET NETNS_SHIM
  ip -o link show | awk -F': ' '{print $2}' | sort > "$NETNS_STATE/root-links"
  NETNS_EXIT_HOOKS=()
  trap netns_cleanup EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
}

netns_on_exit() { NETNS_EXIT_HOOKS+=("$*"); }

netns_ns() { echo "$NETNS_PREFIX-$1"; }
netns_addr() { cat "$NETNS_STATE/$1.addr"; }
netns_dev() { cat "$NETNS_STATE/$1.dev"; }

netns_hosts() {
  [ -n "${NETNS_PREFIX:-}" ] || { echo "netns_hosts: call netns_init first" >&2; return 1; }
  local br="$NETNS_PREFIX-br" i=0 h ns
  ip netns add "$br" || return 1
  ip -n "$br" link set lo up
  ip -n "$br" link add br0 type bridge || return 1
  ip -n "$br" link set br0 up
  for h in "$@"; do
    i=$((i + 1))
    ns=$(netns_ns "$h")
    ip netns add "$ns" || return 1
    ip -n "$br" link add "h$i" type veth peer name eth0 netns "$ns" || return 1
    ip -n "$br" link set "h$i" master br0 up
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "$NETNS_SUBNET.$i/24" dev eth0
    ip -n "$ns" link set eth0 up
    echo "$NETNS_SUBNET.$i" > "$NETNS_STATE/$h.addr"
    echo eth0 > "$NETNS_STATE/$h.dev"
    : > "$NETNS_STATE/$h.env"
  done
  # Wait for the links to come up (carrier), at most 2 s.
  local t
  for h in "$@"; do
    for t in $(seq 20); do
      ip -n "$(netns_ns "$h")" -o link show eth0 | grep -q 'state UP' && break
      sleep 0.1
    done
  done
  # Permanent neighbour entries: no ARP on the links, so a partition (which drops ARP too) heals
  # at once instead of after neighbour re-resolution.
  local a b mac
  for a in "$@"; do
    for b in "$@"; do
      [ "$a" = "$b" ] && continue
      mac=$(ip -n "$(netns_ns "$b")" -o link show eth0 | sed -n 's/.*link\/ether \([0-9a-f:]*\).*/\1/p')
      ip -n "$(netns_ns "$a")" neigh replace "$(netns_addr "$b")" lladdr "$mac" dev eth0 nud permanent
    done
  done
}

netns_single() {
  [ -n "${NETNS_PREFIX:-}" ] || { echo "netns_single: call netns_init first" >&2; return 1; }
  local h=$1 ns
  ns=$(netns_ns "$h")
  ip netns add "$ns" || return 1
  ip -n "$ns" link set lo up
  echo 127.0.0.1 > "$NETNS_STATE/$h.addr"
  echo lo > "$NETNS_STATE/$h.dev"
  : > "$NETNS_STATE/$h.env"
}

netns_env() { cat "$NETNS_STATE/$1.env"; }

netns_exec() {
  local h=$1
  shift
  local -a envs=()
  mapfile -t envs < "$NETNS_STATE/$h.env"
  ip netns exec "$(netns_ns "$h")" env "${envs[@]}" "$@"
}

# clsact on HOST's device, once.
netns__clsact() {
  local ns dev
  ns=$(netns_ns "$1") dev=$(netns_dev "$1")
  tc -n "$ns" qdisc show dev "$dev" | grep -q clsact || tc -n "$ns" qdisc add dev "$dev" clsact
}

# The cBPF bytecode that drops a packet with probability P (BRIEF §6): drop when a random word
# is >= T = (1-P)*2^32.
netns__loss_bytecode() {
  local t
  t=$(awk -v p="$1" 'BEGIN { t = (1 - p) * 4294967296; if (t > 4294967295) t = 4294967295;
                            if (t < 0) t = 0; printf "%.0f", t }')
  echo "4,32 0 0 4294963256,53 0 1 $t,6 0 0 2,6 0 0 0"
}

netns_impair() {
  local h=$1
  shift
  local loss=0 delay=0 jitter=0 dup=0 reorder=0 reorder_ms=2 kv
  for kv in "$@"; do
    case $kv in
      loss=*) loss=${kv#loss=} ;;
      delay=*) delay=${kv#delay=} ;;
      jitter=*) jitter=${kv#jitter=} ;;
      dup=*) dup=${kv#dup=} ;;
      reorder=*) reorder=${kv#reorder=} ;;
      reorder_ms=*) reorder_ms=${kv#reorder_ms=} ;;
      *) echo "netns_impair: unknown impairment '$kv'" >&2; return 2 ;;
    esac
  done
  local ns dev
  ns=$(netns_ns "$h") dev=$(netns_dev "$h")
  netns__clsact "$h" || return 1
  # Loss: cBPF on egress, pref 10 (the partition filter is pref 1).
  tc -n "$ns" filter del dev "$dev" egress pref 10 2>/dev/null
  if awk -v p="$loss" 'BEGIN { exit !(p > 0) }'; then
    tc -n "$ns" filter add dev "$dev" egress pref 10 bpf da bytecode "$(netns__loss_bytecode "$loss")" ||
      return 1
  fi
  : > "$NETNS_STATE/$h.env"
  local rest
  rest=$(awk -v d="$delay" -v j="$jitter" -v u="$dup" -v r="$reorder" 'BEGIN { print (d + j + u + r > 0) }')
  [ "$rest" = 1 ] || return 0
  if [ "${NETNS_HAVE_NETEM:-0}" = 1 ]; then
    local -a args=(delay "${delay}ms")
    awk -v j="$jitter" 'BEGIN { exit !(j > 0) }' && args+=("${jitter}ms")
    args+=(duplicate "$(awk -v p="$dup" 'BEGIN { print p * 100 }')%")
    awk -v p="$reorder" 'BEGIN { exit !(p > 0) }' &&
      args+=(reorder "$(awk -v p="$reorder" 'BEGIN { print p * 100 }')%")
    tc -n "$ns" qdisc replace dev "$dev" root netem "${args[@]}" || return 1
    return 0
  fi
  [ -n "$NETNS_SHIM" ] && [ -f "$NETNS_SHIM" ] || {
    echo "netns_impair: no netem here and NETNS_SHIM (fbsched-netshim) not set or missing" >&2
    return 1
  }
  local skip="127.0.0.0/8" dest="0.0.0.0/0"
  if [ "$dev" = lo ]; then
    skip="255.255.255.255/32" dest="127.0.0.0/8"
  else
    skip="127.0.0.0/8,$(netns_addr "$h")/32"
  fi
  {
    echo "LD_PRELOAD=$NETNS_SHIM"
    echo "FBSCHED_NETSHIM_DELAY_MS=$delay"
    echo "FBSCHED_NETSHIM_JITTER_MS=$jitter"
    echo "FBSCHED_NETSHIM_DUP=$dup"
    echo "FBSCHED_NETSHIM_REORDER=$reorder"
    echo "FBSCHED_NETSHIM_REORDER_MS=$reorder_ms"
    echo "FBSCHED_NETSHIM_DEST=$dest"
    echo "FBSCHED_NETSHIM_SKIP=$skip"
  } > "$NETNS_STATE/$h.env"
}

netns_partition() {
  local h=$1 mode=${2:-filter} ns dev
  ns=$(netns_ns "$h") dev=$(netns_dev "$h")
  if [ "$mode" = down ]; then
    ip -n "$ns" link set "$dev" down
    return
  fi
  netns__clsact "$h" || return 1
  tc -n "$ns" filter add dev "$dev" egress pref 1 bpf da bytecode "1,6 0 0 2" &&
    tc -n "$ns" filter add dev "$dev" ingress pref 1 bpf da bytecode "1,6 0 0 2"
}

netns_heal() {
  local h=$1 ns dev
  ns=$(netns_ns "$h") dev=$(netns_dev "$h")
  tc -n "$ns" filter del dev "$dev" egress pref 1 2>/dev/null
  tc -n "$ns" filter del dev "$dev" ingress pref 1 2>/dev/null
  ip -n "$ns" link set "$dev" up
}

netns_assert_isolated() {
  local now ok=0 ns links
  now=$(ip -o link show | awk -F': ' '{print $2}' | sort)
  if [ "$now" != "$(cat "$NETNS_STATE/root-links")" ]; then
    echo "netns_assert_isolated: the root namespace's interfaces changed:"
    diff <(cat "$NETNS_STATE/root-links") <(echo "$now")
    ok=1
  fi
  for ns in $(ip netns list | awk '{print $1}' | grep "^$NETNS_PREFIX-" | grep -v -- '-br$'); do
    links=$(ip -n "$ns" -o link show | awk -F': ' '{sub(/@.*/, "", $2); print $2}' | sort | tr '\n' ' ')
    case $links in
      "eth0 lo " | "lo ") ;;
      *) echo "netns_assert_isolated: $ns holds unexpected links: $links"; ok=1 ;;
    esac
  done
  return $ok
}

netns_cleanup() {
  local rc=$? hook ns pids
  for hook in "${NETNS_EXIT_HOOKS[@]}"; do eval "$hook" || true; done
  if [ -n "${NETNS_PREFIX:-}" ]; then
    for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep "^$NETNS_PREFIX-"); do
      pids=$(ip netns pids "$ns" 2>/dev/null)
      if [ -n "$pids" ]; then
        # shellcheck disable=SC2086
        kill -TERM $pids 2>/dev/null
        for _ in 1 2 3 4 5 6 7 8 9 10; do
          pids=$(ip netns pids "$ns" 2>/dev/null)
          [ -z "$pids" ] && break
          sleep 0.1
        done
        # shellcheck disable=SC2086
        [ -n "$pids" ] && kill -KILL $pids 2>/dev/null
      fi
      ip netns del "$ns" 2>/dev/null
    done
  fi
  [ -n "${NETNS_STATE:-}" ] && rm -rf "$NETNS_STATE"
  trap - EXIT
  exit "$rc"
}
