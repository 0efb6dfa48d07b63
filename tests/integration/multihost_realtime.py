#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 12: real time across hosts with a 2-s partition of the scheduler's host.

Run by multihost_realtime.sh inside the namespaces it made (NETNS_PREFIX, NETNS_STATE).
The executor (robot) falls back within 3 T_FS of the cut (--fallback-after 2) and resumes
within 2 T_FS of the heal; no command is applied twice. The cut and heal are timed on
CLOCK_MONOTONIC (one clock for every namespace) and mapped to the executor's virtual time
through its status lines, read as they arrive: offset = min(arrival - virtual time). That
maps the cut and the heal to virtual times no later than the true ones, and each is taken
when the tc command is issued (it takes effect after), so the measured fallback and resume
delays can only come out longer than the real ones.
"""
import csv
import os
import re
import subprocess
import sys
import time

bin_dir, src, vendor = sys.argv[1:4]
prefix, state = os.environ["NETNS_PREFIX"], os.environ["NETNS_STATE"]
T_FS = 0.020
ns = lambda h: f"{prefix}-{h}"  # noqa: E731
addr = {h: open(os.path.join(state, h + ".addr")).read().strip() for h in ("robot", "edge", "ops")}
out = os.path.join(state, "out")
fails = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        fails.append(what)


sets = ["--set", "fallback_after=2"] + [a for h in addr for a in ("--set", f"{h}_address={addr[h]}")]
procs = {}
for h in ("ops", "edge", "robot"):
    log = open(os.path.join(state, h + ".out"), "w")
    procs[h] = subprocess.Popen(
        ["ip", "netns", "exec", ns(h), "timeout", "-s", "KILL", "100", os.path.join(bin_dir, "fbsched-launch"),
         os.path.join(src, "deploy/realtime.yaml"), "--host", h, "--domain", "90", "--dds-vendor", vendor,
         "--out", out, "--quiet", "--accept-degraded"] + sets, stdout=log, stderr=subprocess.STDOUT)

# Follow the executor's status lines: (arrival on CLOCK_MONOTONIC, virtual time).
exe_log = os.path.join(out, "logs", "executor.log")
pairs, pos, buf = [], 0, ""


def follow():
    global pos, buf
    try:
        with open(exe_log) as f:
            f.seek(pos)
            chunk = f.read()
            pos = f.tell()
    except FileNotFoundError:
        return
    now = time.monotonic()
    buf += chunk
    *lines, buf = buf.split("\n")
    for line in lines:
        w = line.split()
        if len(w) >= 3 and w[0] == "@status" and w[1] in ("running", "degraded"):
            pairs.append((now, float(w[2])))


# One tc process, started now and fed at the cut and the heal: exec'ing tc then took up to
# 0.6 s on the loaded machine.
subprocess.run(["tc", "-n", ns("edge"), "qdisc", "add", "dev", "eth0", "clsact"], check=True)
tc_batch = subprocess.Popen(["tc", "-n", ns("edge"), "-force", "-batch", "-"], stdin=subprocess.PIPE, text=True)


def tc(*lines):
    tc_batch.stdin.write("".join(line + "\n" for line in lines))
    tc_batch.stdin.flush()


deadline = time.monotonic() + 60
while time.monotonic() < deadline and not (pairs and pairs[-1][1] >= 1.0):
    follow()
    time.sleep(0.002)
check(bool(pairs) and pairs[-1][1] >= 1.0, "the real-time run reaches virtual t = 1 s")
cut = time.monotonic()
tc('filter add dev eth0 egress pref 1 bpf da bytecode "1,6 0 0 2"',
   'filter add dev eth0 ingress pref 1 bpf da bytecode "1,6 0 0 2"')
cut_done = time.monotonic()
while time.monotonic() < cut + 2.0:
    follow()
    time.sleep(0.002)
heal = time.monotonic()
tc("filter del dev eth0 egress pref 1", "filter del dev eth0 ingress pref 1")
heal_done = time.monotonic()
tc_batch.stdin.close()
tc_batch.wait(10)
while procs["robot"].poll() is None:
    follow()
    time.sleep(0.002)
rcs = {h: p.wait(60) for h, p in procs.items()}
for h, rc in rcs.items():
    check(rc == 0, f"host {h}: fbsched-launch --host {h} --accept-degraded exits 0 (got {rc})")
    if rc != 0:
        print(open(os.path.join(state, h + ".out")).read()[-3000:])

offset = min(m - v for m, v in pairs)
v_cut, v_heal = cut - offset, heal - offset
print(f"cut at virtual {v_cut:.3f} s (tc took {1e3 * (cut_done - cut):.1f} ms), healed at {v_heal:.3f} s "
      f"(tc {1e3 * (heal_done - heal):.1f} ms); {len(pairs)} status lines")
rows = list(csv.DictReader(open(os.path.join(out, "scheduler.csv"))))
t = [float(r["t"]) for r in rows]
outcome = [r["outcome"] for r in rows]
check(len(rows) == 200, f"all 200 FS invocations ran (got {len(rows)})")
fb = next((i for i in range(len(rows)) if t[i] >= v_cut - T_FS and outcome[i] == "no_answer"), None)
check(fb is not None, "the executor fell back during the partition")
if fb is not None:
    d = t[fb] - v_cut
    print(f"fallback at t = {t[fb]:.3f} s, {d * 1e3:.0f} ms = {d / T_FS:.2f} T_FS after the cut")
    check(d <= 3 * T_FS, "fallback within 3 T_FS of the cut")
back = next((i for i in range(len(rows)) if t[i] >= v_heal and outcome[i] == "applied"), None)
check(back is not None, "control resumed after the heal")
if back is not None:
    d = t[back] - v_heal
    print(f"resumed at t = {t[back]:.3f} s, {d * 1e3:.0f} ms = {d / T_FS:.2f} T_FS after the heal")
    check(d <= 2 * T_FS, "resume within 2 T_FS of the heal")
    during = outcome[fb:back] if fb is not None else []
    check("applied" not in during[:-1] if during else True, "nothing applied while cut off")
applied = outcome.count("applied")
fleet = list(csv.DictReader(open(os.path.join(out, "executor", "fleet.csv"))))
check(int(fleet[0]["applied"]) == applied, f"fleet.csv counts the same {applied} applied invocations")
# Every applied invocation applied a command not applied before (the acceptance refuses a
# sequence number that is not newer than the last applied): the scheduler made at least as many
# decisions as were applied, and the refused stale answers were counted, not applied.
# The final status: "N decisions, M answered again" (progress lines: "N decisions").
counts = re.findall(r"(\d+) decisions\b", open(os.path.join(out, "logs", "scheduler.log")).read())
decisions = int(counts[-1]) if counts else -1
exe_err = open(exe_log).read()
stale = exe_err.count("is not newer than the last command applied")
print(f"{applied} applied, {outcome.count('held')} held, {outcome.count('no_answer')} fallback; "
      f"scheduler decisions {decisions}; stale answers refused {stale}")
check(0 < applied <= decisions, "no decision applied twice (applied <= decisions made)")
sys.exit(1 if fails else 0)
