#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 10, Deliver 2 (hot standby): a primary scheduler (ownership strength
100) and a standby (`--standby`, strength 50) both answer every report of a
lockstep run; the executor, bound to both, obeys the owner of the command
instance. The primary is SIGKILLed at virtual t ~ 2 s. The run must complete
with the bytes of an uninterrupted run (`fbsched simulate`), with 0 fallback
invocations and 0 rejected commands; scheduler.csv's commanded_by column names
the primary last before the kill (the standby may own the commands until the
primary's writer is matched) and the standby from the switch to the end.
usage: standby.py BIN_DIR SOURCE_DIR DOMAIN PRIMARY_VENDOR STANDBY_VENDOR OTHERS_VENDOR
"""
import difflib
import filecmp
import itertools
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check, read_csv, status_time  # noqa: E402

bin_dir, src, domain, v_primary, v_standby, v_rest = sys.argv[1:7]
scenario = os.path.join(src, "deploy/scenarios/paper.yaml")
run = ["--scenario", scenario, "--policy", "ffs", "--noise", "0.1", "--dds-domain", domain]
exe = lambda name: os.path.join(bin_dir, "fbsched-" + name)  # noqa: E731

with Group() as g:
    out = os.path.join(g.tmp, "out")
    ref = os.path.join(g.tmp, "ref")
    subprocess.run([os.path.join(bin_dir, "fbsched"), "simulate", scenario, "--policy", "ffs", "--noise", "0.1", "--out", ref,
                    "--quiet"], check=True, timeout=120)
    logger = g.start("logger", [exe("logger"), *run, "--dds-vendor", v_rest, "--out", out, "--id", "logger"])
    plant = g.start("plant", [exe("plant"), *run, "--dds-vendor", v_rest, "--id", "plant"])
    primary = g.start("scheduler", [exe("scheduler"), *run, "--dds-vendor", v_primary, "--id", "scheduler"])
    standby = g.start("standby", [exe("scheduler"), *run, "--dds-vendor", v_standby, "--id", "standby",
                                  "--standby"])
    check(standby.wait_line(lambda l: l.startswith("@status ready"), 30) is not None, "the standby is ready")
    check(primary.wait_line(lambda l: l.startswith("@status ready"), 30) is not None, "the primary is ready")
    # Paced at real time so that the kill lands mid-run; lockstep all the same (every answer awaited).
    # The wait for a command outlasts the primary's 1 s liveliness lease: the switch needs no timeout.
    executor = g.start("executor", [exe("executor"), *run, "--dds-vendor", v_rest, "--speed", "1",
                                    "--scheduler-id", "scheduler,standby", "--scheduler-timeout", "5",
                                    "--id", "executor"])
    line = primary.wait_line(lambda l: (status_time(l) or 0.0) >= 2.0, 60)
    check(line is not None, "the primary reaches virtual t = 2 s")
    primary.kill()  # SIGKILL
    killed_at = status_time(line)
    rc = executor.wait(60)
    check(rc == 0, f"the executor completes the run, not degraded (exit {rc})")
    check(logger.wait(30) == 0, "the logger writes its outputs and exits 0")
    check(plant.wait(20) == 0, "the plant exits 0")

    rows = read_csv(os.path.join(out, "scheduler.csv"))
    check(len(rows) == 200, f"all 200 FS invocations ran (got {len(rows)})")
    fallbacks = sum(r["outcome"] != "applied" for r in rows)
    check(fallbacks == 0, f"0 fallback invocations (got {fallbacks})")
    by = [r["commanded_by"] for r in rows]
    # Before the primary's writer is matched (Cyclone discovers later than Fast DDS), the
    # standby may own the commands; from then on the stronger primary does, until its death.
    runs = [(b, len(list(n))) for b, n in itertools.groupby(by)]
    check(set(by) == {"scheduler", "standby"}, f"commanded_by: only the two bound schedulers (got {runs})")
    switch = len(by) - by[::-1].index("scheduler")
    check(switch < len(by) and all(b == "standby" for b in by[switch:]),
          f"commanded_by: the primary, then the standby to the end (got {runs})")
    check(float(rows[switch]["t"]) >= killed_at - 0.1,
          f"the standby took over at t = {rows[switch]['t']} s, after the kill at t ~ {killed_at:.2f} s")
    print(f"primary killed after its status at t = {killed_at:.2f} s; standby's first applied command at "
          f"invocation {switch} (t = {rows[switch]['t']} s)")
    for f in ["trajectory.csv", "periods.csv", "utilisation.csv", "jobs.csv"]:
        check(filecmp.cmp(os.path.join(ref, f), os.path.join(out, f), shallow=False),
              f"{f} is byte-identical to the uninterrupted run")
    ref_rows = read_csv(os.path.join(ref, "scheduler.csv"))
    strip = lambda rs: [{k: v for k, v in r.items() if k != "commanded_by"} for r in rs]  # noqa: E731
    check(strip(rows) == strip(ref_rows), "scheduler.csv equals the uninterrupted run but for commanded_by")
    cut = lambda p: open(p).read().split('\n  "provenance": {')[0]  # noqa: E731
    a, b = cut(os.path.join(ref, "summary.json")), cut(os.path.join(out, "summary.json"))
    if a != b:
        print("\n".join(difflib.unified_diff(a.splitlines(), b.splitlines(), "uninterrupted", "standby", lineterm="")))
    check(a == b,
          "summary.json equals the uninterrupted run (up to provenance): 0 rejected, 0 unanswered")
    log = standby.output()
    check("sent again: answered again" in log, "the standby answered the pending report again once it owned the commands")
