#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 11, acceptance: SIGKILL each component of a shipped deployment at a
random time, KILLS times each. Every time:
  - fbsched-launch names the dead component and why;
  - no process of the run is left (the restarted schedulers included);
  - the outputs up to the kill are on disk: CSV files with whole records only,
    and a summary.json that says "complete": false with the reason and the
    virtual time reached;
  - the scheduler (restart: on-failure, required: false in deploy/) is
    restarted and the run completes, with its fallback interval in summary.json.
Prints one line per kill and the counts of complete, partial and empty outputs.

usage: fault_injection.py BIN_DIR SOURCE_DIR DEPLOYMENT DOMAIN KILLS [SEED]
(scripts/fault-injection.sh runs it with KILLS = 30 and records the counts.)
"""
import csv
import json
import os
import random
import re
import shutil
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check  # noqa: E402

bin_dir, src, deployment, domain, kills = sys.argv[1:6]
seed = int(sys.argv[6]) if len(sys.argv) > 6 else int(time.time())
rng = random.Random(seed)
components = ["plant", "executor", "scheduler", "logger"]
# Ten simulated seconds paced at 4x real time: 2.5 s of wall time in which to kill.
run_wall = 2.5
# The deployment's lockstep executor, paced so that a kill lands inside the run, and waiting
# 0.1 s (not 1 s) for each command, so that a lost scheduler is fallen back on (the shipped
# deployments' variables).
run_args = ["--set", "duration=10", "--set", "executor_speed=4", "--set", "scheduler_timeout=0.1"]
print(f"fault injection on {deployment}, {kills} kill(s) per component, seed {seed}")


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie is not an orphan: it is dead and waits for its parent.
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def whole_csv(path):
    """None if the file is valid CSV with whole records only, else what is wrong."""
    with open(path, "rb") as f:
        data = f.read()
    if not data:
        return "empty (no header)"
    if not data.endswith(b"\n"):
        return "torn last line"
    rows = list(csv.reader(data.decode("utf-8").splitlines()))
    width = len(rows[0])
    bad = [i for i, r in enumerate(rows) if len(r) != width]
    return f"rows {bad[:3]} do not have {width} fields" if bad else None


counts = {"complete": 0, "partial": 0, "empty": 0}
failures = []


category = [None]


def one(victim, i):
    with Group() as g:
        out = os.path.join(g.tmp, "out")
        dep = os.path.join(src, "deploy", deployment + ".yaml")
        launch = g.start("launch", [os.path.join(bin_dir, "fbsched-launch"), dep, "--domain", domain,
                                    "--out", out, *run_args])
        running = launch.wait_line(lambda l: re.search(r"executor \(pid \d+\): running", l) is not None, 60)
        check(running is not None, f"{victim} #{i}: the run starts")
        delay = rng.uniform(0.0, run_wall * 0.8)
        time.sleep(delay)
        pids = {}
        for line in launch.output().splitlines():
            m = re.search(r"\] (\w+) \(pid (\d+)\)", line)
            if m:
                pids.setdefault(m.group(1), set()).add(int(m.group(2)))
        victim_pid = max(pids[victim])
        try:
            os.kill(victim_pid, signal.SIGKILL)
        except ProcessLookupError:
            check(False, f"{victim} #{i}: still running {delay:.2f} s into the run, when killed")
        rc = launch.wait(60)
        text = launch.output()
        check(re.search(rf"component '{victim}' \(pid {victim_pid}\) was killed by signal 9", text) is not None,
              f"{victim} #{i} killed {delay:.2f} s into the run: the launcher names it")
        for line in text.splitlines():
            m = re.search(r"\] (\w+) \(pid (\d+)\)", line) or re.search(r"component '(\w+)' restarted \(pid (\d+)", line)
            if m:
                pids.setdefault(m.group(1), set()).add(int(m.group(2)))
        left = [(n, p) for n, ps in pids.items() for p in ps if alive(p)]
        check(not left, f"{victim} #{i}: no process is left ({left})")

        summary_path = os.path.join(out, "summary.json")
        if not os.path.exists(summary_path):
            print(f"EMPTY {victim} #{i}: no summary.json (launcher exit {rc})")
            return "empty"
        with open(summary_path) as f:
            s = json.load(f)
        category[0] = "complete" if s["complete"] else "partial"  # counted even if a check fails
        for name in ("trajectory", "scheduler", "periods", "utilisation", "jobs", "events"):
            path = os.path.join(out, name + ".csv")
            check(os.path.exists(path), f"{victim} #{i}: {name}.csv exists")
            why = whole_csv(path)
            check(why is None, f"{victim} #{i}: {name}.csv is valid CSV with whole records ({why})")
        sched = s["scheduler"]
        if victim == "scheduler":
            check(rc in (0, 3), f"scheduler #{i}: the run goes on and completes (launcher exit {rc})")
            check(s["complete"], f"scheduler #{i}: summary.json is complete")
            check(re.search(r"restarting component 'scheduler'", text) is not None,
                  f"scheduler #{i}: the launcher restarts it")
            if sched["fallback_invocations"] > 0:
                check(sched["fallback_first"] <= sched["fallback_last"],
                      f"scheduler #{i}: fallback from t = {sched['fallback_first']} s to "
                      f"{sched['fallback_last']} s ({sched['fallback_invocations']} invocations)")
            else:
                # Killed after the last report was answered: nothing to fall back on.
                check(s["verdict"]["kind"] == "valid", f"scheduler #{i}: no fallback, a valid run")
            rows = list(csv.DictReader(open(os.path.join(out, "scheduler.csv"), newline="")))
            fell = [float(r["t"]) for r in rows if r["outcome"] in ("no_answer", "rejected")]
            check(len(fell) == sched["fallback_invocations"],
                  f"scheduler #{i}: scheduler.csv has the same {len(fell)} fallbacks")
            print(f"  scheduler #{i}: {len(rows)} invocations, {len(fell)} fell back"
                  + (f", t = {min(fell):.2f} .. {max(fell):.2f} s" if fell else ""))
        else:
            check(rc not in (0, 3), f"{victim} #{i}: the run fails (launcher exit {rc})")
            check(not s["complete"], f"{victim} #{i}: summary.json says complete: false")
            inc = s["incomplete"]
            check(inc["reason"] != "" and inc["reached"] is not None and 0 <= inc["reached"] <= s["duration"],
                  f"{victim} #{i}: reached t = {inc['reached']} s: {inc['reason']}")
            traj = list(csv.DictReader(open(os.path.join(out, "trajectory.csv"), newline="")))
            if traj:
                check(float(traj[-1]["t"]) + 0.001 + 1e-9 >= inc["reached"],
                      f"{victim} #{i}: trajectory.csv reaches t = {traj[-1]['t']} s")
        shutil.rmtree(g.tmp, ignore_errors=True)  # kept when a check failed
        return "complete" if s["complete"] else "partial"



for victim in components:
    for i in range(int(kills)):
        category[0] = "empty"
        try:
            one(victim, i)
        except AssertionError as e:
            failures.append(f"{victim} #{i}: {e}")
            print(f"FAILED {victim} #{i}: {e}")
        counts[category[0]] += 1

total = sum(counts.values())
print(f"{deployment}: {total} kills: {counts['complete']} complete, {counts['partial']} partial, "
      f"{counts['empty']} empty outputs; {len(failures)} failed a check")
check(counts["empty"] == 0, "no kill left the outputs empty")
check(not failures, f"every kill passed its checks ({len(failures)} failed: {failures[:3]})")
