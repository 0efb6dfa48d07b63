#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# How far can the loop be remote? (issue 12, point 5; docs/multi-host.md). Runs deploy/realtime.yaml
# (the paper's case study at 1x) on three network-namespace hosts (tests/support/netns.sh): robot
# (plant, executor), edge (scheduler), ops (logger), and impairs the executor <-> scheduler path
# in both directions (what robot and edge send to other hosts; plant <-> executor is inside robot
# and never impaired):
#   1. one-way delay d in --delays (ms), no loss;
#   2. loss p in --losses, no delay;
# for each policy in --policies (open and ideal are the references: open never depends on the
# network, ideal's true execution times cross it like ffs's reports) and --seeds seeds. Writes
# OUT/runs.csv (one row per run: policy, delay, loss, seed, the mean and max error, the verdict and
# the reports left unanswered, i.e. fallback invocations) and tools/remote_study.py draws IMG/remote-delay.png and IMG/remote-loss.png and
# prints the table of medians. Needs root (network namespaces); everything it creates it removes.
#
# usage: scripts/remote-study.sh [--delays 0,0.5,1,2,5,10,20] [--losses 0,0.05,0.1,0.2,0.3]
#          [--policies open,ideal,ffs] [--seeds N (3)] [--noise R (0.1)] [--vendor V (cyclonedds)]
#          [--rt-priority N (0)] [--out DIR (results/remote)] [--img DIR (docs/img)]
#          [--bin DIR (build/ci/bin)]
# --rt-priority N gives the plant's and the executor's pacing SCHED_FIFO priority N (root;
# docs/realtime.md): on a shared machine it keeps other work from showing up as network effects.
set -uo pipefail
cd "$(dirname "$0")/.."
delays=0,0.5,1,2,5,10,20 losses=0,0.05,0.1,0.2,0.3 policies=open,ideal,ffs seeds=3 noise=0.1
vendor=cyclonedds rt_priority=0 out=results/remote img=docs/img bin=build/ci/bin
while [ $# -gt 0 ]; do
  [ $# -ge 2 ] || { echo "remote-study.sh: $1 needs a value" >&2; exit 2; }
  case $1 in
    --delays) delays=$2 ;;
    --losses) losses=$2 ;;
    --policies) policies=$2 ;;
    --seeds) seeds=$2 ;;
    --noise) noise=$2 ;;
    --vendor) vendor=$2 ;;
    --rt-priority) rt_priority=$2 ;;
    --out) out=$2 ;;
    --img) img=$2 ;;
    --bin) bin=$2 ;;
    *) echo "remote-study.sh: unknown option '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
  shift 2
done
[[ $rt_priority =~ ^[0-9]+$ ]] && [ "$rt_priority" -le 99 ] ||
  { echo "remote-study.sh: --rt-priority must be 0..99, got '$rt_priority'" >&2; exit 2; }
[[ $seeds =~ ^[1-9][0-9]*$ ]] || { echo "remote-study.sh: --seeds must be a positive integer, got '$seeds'" >&2; exit 2; }
case $vendor in fastdds | cyclonedds) ;; *)
  echo "remote-study.sh: --vendor must be fastdds or cyclonedds, got '$vendor'" >&2; exit 2 ;;
esac
[ -x "$bin/fbsched-launch" ] || { echo "remote-study.sh: $bin/fbsched-launch is missing (build first)" >&2; exit 1; }
# The delay comes from the LD_PRELOAD shim when the kernel has no netem (tests/support/netshim.c).
export NETNS_SHIM=${NETNS_SHIM:-$bin/../lib/fbsched-netshim.so}
py=/usr/bin/python3
[ -x "$py" ] || { echo "remote-study.sh: $py is missing (scripts/install-deps.sh)" >&2; exit 1; }

source tests/support/netns.sh
netns_init study
netns_hosts robot edge ops
mkdir -p "$out" "$img"
tmp=$(mktemp -d)
netns_on_exit "rm -rf '$tmp'"
csv=$out/runs.csv
echo "policy,delay_ms,loss,seed,mean_error_mm,max_error_mm,verdict,unanswered,reason" > "$csv"
sets=(--set "robot_address=$(netns_addr robot)" --set "edge_address=$(netns_addr edge)"
  --set "ops_address=$(netns_addr ops)" --set "noise=$noise" --set "rt_priority=$rt_priority"
  --set "actuation_lead=${ACTUATION_LEAD:-0}")  # 0: as measured in docs/multi-host.md (2026-12-16)

one() {  # POLICY DELAY_MS LOSS SEED
  local policy=$1 d=$2 p=$3 seed=$4 h rc=0
  for h in robot edge; do netns_impair $h delay="$d" loss="$p" || return 1; done
  rm -rf "$tmp/run"
  declare -A pid
  for h in ops edge robot; do
    netns_exec $h timeout -s KILL 90 "$bin/fbsched-launch" deploy/realtime.yaml --host $h \
      --domain 90 --dds-vendor "$vendor" --out "$tmp/run" --quiet --accept-degraded "${sets[@]}" \
      --set "policy=$policy" --set "seed=$seed" > "$tmp/$h.out" 2>&1 &
    pid[$h]=$!
  done
  for h in robot edge ops; do wait "${pid[$h]}" || rc=$?; done
  "$py" - "$tmp/run/summary.json" "$policy" "$d" "$p" "$seed" "$rc" >> "$csv" <<'EOF'
import json, math, sys
path, policy, d, p, seed, rc = sys.argv[1:7]
def num(v):
    return f"{v * 1e3:.6g}" if isinstance(v, (int, float)) and math.isfinite(v) else ""
try:
    s = json.load(open(path))
except (OSError, ValueError) as e:
    print(f"{policy},{d},{p},{seed},,,failed,,\"no summary (launcher exit {rc}): {e}\"")
    sys.exit(0)
err, v, sch = s.get("error", {}), s.get("verdict", {}), s.get("scheduler", {})
reason = v.get("reason", "").replace('"', "'")
print(f"{policy},{d},{p},{seed},{num(err.get('mean'))},{num(err.get('max'))},{v.get('kind', '')},"
      f"{sch.get('unanswered_reports', '')},\"{reason}\"")
EOF
  tail -n 1 "$csv"
}

IFS=, read -ra P <<< "$policies"
IFS=, read -ra D <<< "$delays"
IFS=, read -ra L <<< "$losses"
start=$(date +%s)
for policy in "${P[@]}"; do
  for seed in $(seq "$seeds"); do
    for d in "${D[@]}"; do one "$policy" "$d" 0 "$seed"; done
    for p in "${L[@]}"; do [ "$p" = 0 ] || one "$policy" 0 "$p" "$seed"; done
  done
done
echo "remote-study.sh: $(($(tail -n +2 "$csv" | wc -l))) runs ($vendor, rt priority $rt_priority) in $(($(date +%s) - start)) s, load $(cut -d' ' -f1-3 /proc/loadavg)" | tee "$out/provenance.txt"
netns_assert_isolated || exit 1
"$py" tools/remote_study.py "$csv" "$img" | tee "$out/table.md"
