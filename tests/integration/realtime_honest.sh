#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 13: real time is honest. The paper run in real time (deploy/realtime.yaml), RUNS times,
# each in a network namespace of its own (its own lo: no cross-talk with other DDS tests), under
# one condition:
#   busy K        K competing busy loops (processes this script starts and always reaps)
#   loss P        packet loss P (0..1) on the namespace's lo (tests/support/netns.sh, cBPF)
#   late-plant    the plant starts 1 s late (start_delay), or is stopped (SIGSTOP) for 1 s as soon
#                 as it starts (its process exists, its samples do not), in turn
#   idle          nothing added: the machine as it is
#   unstable      a PID that destabilises the loop (K = -0.96): every run must end diverged
#                 (exit 4, a "diverged" verdict), as it does in lockstep (diverged.sh)
# Each run must either track (exit 0, "valid": true, mean error within RATIO x the lockstep
# reference, computed here with fbsched simulate) or end degraded (exit 3, a "degraded" verdict
# naming the bound it passed), or, where real time failed first and said so, diverged (exit 4:
# so late a control destabilises the plant itself; counted apart). Never a non-finite number or a
# numerical jump in trajectory.csv, never exit 0 with an error above the ratio.
# Degraded runs are counted and reported separately; with REQUIRE_VALID=1 they fail the test too
# (an idle machine must hold real time). The load average is printed before and after.
# RT_PRIORITY=N in the environment runs the plant's and executor's pacing under SCHED_FIFO N.
# usage: realtime_honest.sh BIN_DIR SOURCE_DIR DOMAIN VENDOR RUNS RATIO MODE [ARG]
set -u
bin=$1 src=$2 domain=$3 vendor=$4 runs=$5 ratio=$6 mode=$7 arg=${8:-}
py=/usr/bin/python3
# shellcheck source=../support/netns.sh
source "$src/tests/support/netns.sh"
netns_init rt
tmp=$(mktemp -d)
busy=()
stop_busy() {
  local p
  for p in "${busy[@]}"; do kill -KILL "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
  busy=()
}
netns_on_exit 'stop_busy; rm -rf "$tmp"'
netns_single box

dep="$tmp/realtime.yaml"
cp "$src/deploy/realtime.yaml" "$dep"
sed -i "s|^  scenario: scenarios/paper.yaml|  scenario: $src/deploy/scenarios/paper.yaml|" "$dep"
grep -q "scenario: $src/deploy/scenarios/paper.yaml" "$dep" || { echo "FAIL: no scenario line in the deployment"; exit 1; }
case $mode in
  busy)
    for _ in $(seq "$arg"); do
      ( while :; do :; done ) &
      busy+=($!)
    done
    echo "started ${#busy[@]} busy loops: ${busy[*]}" ;;
  loss)
    netns_impair box loss="$arg" || { echo "FAIL: could not impair the namespace's lo"; exit 1; }
    echo "packet loss $arg on the namespace's lo" ;;
  late-plant)
    sed "/^    component: plant/a\\    start_delay: 1.0" "$dep" > "$tmp/late.yaml"
    grep -q "start_delay: 1.0" "$tmp/late.yaml" || { echo "FAIL: could not delay the plant"; exit 1; } ;;
  idle) ;;
  unstable)
    sed 's/^pid: {K: 0.96,/pid: {K: -0.96,/; s/^name: paper/name: unstable/' \
      "$src/deploy/scenarios/paper.yaml" > "$tmp/unstable.yaml"
    grep -q "K: -0.96" "$tmp/unstable.yaml" || { echo "FAIL: could not destabilise the PID"; exit 1; }
    sed -i "s|^  scenario: .*|  scenario: $tmp/unstable.yaml|" "$dep" ;;
  *) echo "FAIL: unknown mode $mode"; exit 2 ;;
esac

# The lockstep reference: the same scenario and run parameters in process (byte-identical to a
# lockstep deployment, composed.* and dist.lockstep.* tests).
"$bin/fbsched" simulate "$src/deploy/scenarios/paper.yaml" --policy ffs --noise 0.1 --seed 1 \
  --out "$tmp/ref" --quiet || { echo "FAIL: the lockstep reference did not run"; exit 1; }
ref=$($py -c 'import json,sys; print(json.load(open(sys.argv[1]))["error"]["mean"])' "$tmp/ref/summary.json")
echo "lockstep reference: mean error $($py -c "print(f'{$ref*1e3:.3f}')") mm; bound for a valid run ${ratio}x"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"

# The processes under PID (timeout -> fbsched-launch -> its components), ours all.
descendants() {
  local p
  for p in $(ps --ppid "$1" -o pid= 2>/dev/null); do echo "$p"; descendants "$p"; done
}
fail=0 tracked=0 degraded=0 late=0 ratios=()
for i in $(seq "$runs"); do
  out="$tmp/run$i"
  d=$dep
  [ "$mode" = late-plant ] && [ $((i % 2)) -eq 1 ] && d="$tmp/late.yaml"
  netns_exec box timeout -s KILL 150 "$bin/fbsched-launch" "$d" --domain "$domain" \
    --dds-vendor "$vendor" --out "$out" --quiet ${RT_PRIORITY:+--set rt_priority=$RT_PRIORITY} \
    > "$tmp/launch$i.out" 2>&1 &
  launcher=$!
  if [ "$mode" = late-plant ] && [ $((i % 2)) -eq 0 ]; then
    # The plant, once the launcher has started it: stopped for 1 s just after its start.
    plant=""
    for _ in $(seq 250); do
      plant=$(for p in $(descendants "$launcher"); do ps -o pid=,comm= -p "$p"; done 2>/dev/null |
        awk '$2 == "fbsched-plant" {print $1}')
      [ -n "$plant" ] && break
      sleep 0.02
    done
    if [ -n "$plant" ]; then
      kill -STOP "$plant"; sleep 1; kill -CONT "$plant"
      echo "run $i: plant $plant stopped for 1 s as soon as it started"
    else
      echo "FAIL: run $i: did not find the plant process"; fail=1
    fi
  fi
  wait "$launcher"
  rc=$?
  verdict=$($py - "$out" "$ref" "$ratio" "$rc" "$mode" <<'EOF'
import csv, json, math, os, sys
out, ref, ratio, rc, mode = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
try:
    s = json.load(open(os.path.join(out, "summary.json")))
except Exception as e:  # noqa: BLE001
    print(f"FAIL no summary.json ({e})"); sys.exit()
v, e = s["verdict"], s["error"]["mean"]
e = math.inf if e is None else e  # null: not a finite number
# A numerical blow-up jumps (pos_x went from 0.0129 m to -2.5e51 m in one grid step, issue 13). A
# loop that late control destabilises grows fast too, as its controller has no saturation: on a
# machine at load 11-21 (2026-12-16) such runs grew by factors of 3 to 85 in one 1-ms grid step
# before diverge_above stopped them, and said so (degraded first). So every value is finite, and
# no position grows more than 1000-fold (+ 1 m) from one grid point to the next.
jump = None
prev = {}
with open(os.path.join(out, "trajectory.csv"), newline="") as f:
    for row in csv.DictReader(f):
        for k, val in row.items():
            if k == "err" or k.startswith("pos_"):
                x = float(val) if val else math.nan
                if not math.isfinite(x):
                    jump = jump or f"{k} = {val} at t = {row['t']}"
                elif k in prev and abs(x) > 1000 * abs(prev[k]) + 1.0:
                    jump = jump or f"{k} from {prev[k]:.4g} to {x:.4g} m at t = {row['t']}"
                prev[k] = x
# Did a timing bound fail before (the components' status lines say "real time not held")?
timing = ""
for c in ("executor", "plant"):
    try:
        timing = timing or next((ln.split(" ", 3)[3].strip() for ln in open(os.path.join(out, "logs", c + ".log"))
                                 if ln.startswith("@status degraded") and "real time not held" in ln), "")
    except (OSError, IndexError):
        pass
tail = f"mean {e * 1e3:.3f} mm ({e / ref:.2f}x)"
if mode == "unstable":
    ok = rc == 4 and not s["valid"] and v["kind"] == "diverged" and v["reason"].startswith("diverged at t = ")
    print(("DIVERGED " if ok else f"FAIL exit {rc}, verdict {v['kind']}: ") + f"{v['reason']}; reached {v.get('reached')} s")
elif jump:
    print(f"FAIL the numbers blew up: {jump}; exit {rc}, verdict {v['kind']} {v['reason']}")
elif rc == 0 and s["valid"] and v["kind"] == "valid":
    print(("TRACKED " if e <= ratio * ref else "FAIL valid but off: ") + tail)
elif rc == 3 and not s["valid"] and v["kind"] == "degraded" and v["reason"]:
    print(f"DEGRADED {tail}; {v['reason']}")
elif rc == 4 and v["kind"] == "diverged" and timing:
    # Honest too: real time failed first (said so), and the late control then destabilised the
    # plant, which grew smoothly until the bound stopped the run.
    print(f"LATE-DIVERGED {v['reason']}; first: {timing}")
else:
    print(f"FAIL exit {rc}, valid {s['valid']}, verdict {v['kind']}: {v['reason']}; {tail}")
EOF
)
  echo "run $i ($vendor, $mode $arg): exit $rc: $verdict"
  # The executor's and the plant's own timing figures (their last status line).
  for c in executor plant; do
    grep -h "^@status stopped" "$out/logs/$c.log" 2>/dev/null | tail -n 1 |
      sed -n "s/^@status stopped [0-9.]* \(done: \)\{0,1\}/    $c: /p" | sed 's/: [0-9]* executors, /: /'
  done
  case $verdict in
    TRACKED*) tracked=$((tracked + 1)); ratios+=("$(echo "$verdict" | sed -n 's/.*(\([0-9.]*\)x).*/\1/p')") ;;
    DIVERGED*) tracked=$((tracked + 1)) ;;  # what an unstable loop must do
    DEGRADED*) degraded=$((degraded + 1)); [ "${REQUIRE_VALID:-0}" = 1 ] && fail=1 ;;
    LATE-DIVERGED*) late=$((late + 1)); [ "${REQUIRE_VALID:-0}" = 1 ] && fail=1 ;;
    *) fail=1; tail -n 20 "$tmp/launch$i.out"
       for f in "$out"/logs/*.log; do [ -f "$f" ] && { echo "== $f"; tail -n 5 "$f"; }; done ;;
  esac
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
[ "$mode" = unstable ] && echo "summary ($vendor, $mode): $runs runs: $tracked ended diverged, as they must"
[ "$mode" = unstable ] || echo "summary ($vendor, $mode $arg): $runs runs: $tracked tracked within ${ratio}x" \
  "(ratios ${ratios[*]:-none}), $degraded degraded (exit 3), $late diverged after real time failed" \
  "(exit 4), $((runs - tracked - degraded - late)) failed"
stop_busy
exit $fail
