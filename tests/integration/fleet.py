#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 6, fleets: three executor processes of five executors each share one
scheduler in real time. One process is killed (-9) mid-run and restarted with
the same ids: the others miss no decision (unless they say they were degraded:
exit 3 on a loaded machine), and the restarted executors rejoin
and are steered again. Then an executor whose id collides with a live one is
refused with a clear error.
usage: fleet.py BIN_DIR SOURCE_DIR DOMAIN VENDOR
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check, read_csv, status_time  # noqa: E402

bin_dir, src, domain, vendor = sys.argv[1:5]
scenario = os.path.join(src, "deploy/scenarios/paper.yaml")
dds = ["--dds-vendor", vendor, "--dds-domain", domain]
exe = lambda name: os.path.join(bin_dir, "fbsched-" + name)  # noqa: E731


def executors(g, name, first, duration, out):
    return g.start(name, [exe("executor"), "--mode", "realtime", "--scenario", scenario, "--noise", "0.1",
                          "--executors", "5", "--executor-id", str(first), "--duration", str(duration),
                          "--out", out, "--id", name, *dds])


with Group() as g:
    sched = g.start("scheduler", [exe("scheduler"), "--scenario", scenario, "--id", "scheduler", *dds])
    a = executors(g, "a", 1, 6, os.path.join(g.tmp, "a"))
    b = executors(g, "b", 6, 6, os.path.join(g.tmp, "b1"))
    c = executors(g, "c", 11, 6, os.path.join(g.tmp, "c"))
    # running, or degraded if this loaded machine made it miss a real-time bound
    check(b.wait_line(lambda l: (status_time(l) or status_time(l, "degraded") or 0.0) >= 2.0, 30) is not None,
          "the fleet runs")
    b.kill()  # kill -9 one executor process mid-run
    b.wait(5)
    time.sleep(0.5)
    b2 = executors(g, "b-restarted", 6, 3, os.path.join(g.tmp, "b2"))
    check(b2.wait_line(lambda l: l.startswith("@status running"), 20) is not None, "the restarted executors run")
    # A collision: ids 14..18 overlap the live ids 11..15 of process c.
    clash = executors(g, "clash", 14, 3, os.path.join(g.tmp, "clash"))
    rc = clash.wait(20)
    check(rc == 1, f"an executor whose ids collide with live ones is refused (exit {rc})")
    check("executor id 14, 15 is already used by a live executor" in clash.output(),
          "the error names the colliding ids")
    exits = {}
    for p in (a, c, b2):
        # 3: completed, degraded (a restarted fleet or a loaded machine may pass a real-time bound).
        rc = exits[p.name] = p.wait(30)
        check(rc in (0, 3), f"executor process {p.name} finishes (exit {rc})")
    for name in ("a", "c"):
        rows = read_csv(os.path.join(g.tmp, name, "fleet.csv"))
        check(len(rows) == 5, f"{name}: five executors recorded")
        # A missed decision is allowed only in a process that says it was degraded (exit 3: its
        # pacing fell behind on a loaded machine, as dist.fleet100), never in one that exits 0.
        degraded = exits[name] == 3
        for r in rows:
            check(int(r["reports"]) == 300 and (int(r["missed_decisions"]) == 0 or degraded),
                  f"{name}: executor {r['executor_id']} answered for all its reports ({r['reports']}), "
                  f"missed {r['missed_decisions']} decisions though process b was killed and restarted"
                  f"{' (degraded: allowed)' if int(r['missed_decisions']) else ''}")
    rows = read_csv(os.path.join(g.tmp, "b2", "fleet.csv"))
    print("restarted:", [(r["executor_id"], r["reports"], r["applied"], r["held"], r["fallback"]) for r in rows])
    check(len(rows) == 5 and all(int(r["reports"]) == 150 and int(r["applied"]) >= 140 for r in rows),
          "the restarted executors rejoin and are steered again")
    check(sched.p.poll() is None, "the scheduler kept serving throughout")
