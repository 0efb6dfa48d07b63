#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 5, Deliver 6: the scheduler is killed (-9) at virtual t = 2 s during
overload; the executor finishes under fallback, the logger records the loss,
nothing hangs; a scheduler restarted afterwards resumes control.
usage: scheduler_loss.py BIN_DIR SOURCE_DIR DOMAIN VENDOR
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check, read_csv, status_time  # noqa: E402

bin_dir, src, domain, vendor = sys.argv[1:5]
scenario = os.path.join(src, "deploy/scenarios/paper.yaml")
common = ["--scenario", scenario, "--policy", "ffs", "--noise", "0.1", "--dds-vendor", vendor, "--dds-domain", domain]
exe = lambda name: os.path.join(bin_dir, "fbsched-" + name)  # noqa: E731

with Group() as g:
    out = os.path.join(g.tmp, "out")
    logger = g.start("logger", [exe("logger"), *common, "--out", out, "--id", "logger"])
    plant = g.start("plant", [exe("plant"), *common, "--id", "plant"])
    first = g.start("scheduler-1", [exe("scheduler"), *common, "--id", "scheduler-1"])
    # Paced at real time, with a short per-invocation wait for the scheduler.
    executor = g.start("executor", [exe("executor"), *common, "--speed", "1", "--scheduler-timeout", "0.1",
                                    "--id", "executor"])
    line = first.wait_line(lambda l: (status_time(l) or 0.0) >= 2.0, 40)
    check(line is not None, "the scheduler reaches virtual t = 2 s")
    first.kill()  # kill -9
    killed_at = status_time(line)
    first.wait(5)
    time.sleep(1.6)  # longer than the 1 s liveliness lease: the loss is detected
    # The executor's virtual time when the new scheduler starts.
    times = [status_time(l, s) for l in executor.output().splitlines() for s in ("running", "degraded")]
    restart_at = max(x for x in times if x is not None)
    second = g.start("scheduler-2", [exe("scheduler"), *common, "--id", "scheduler-2"])
    rc = executor.wait(40)
    # The fallback ran: the run completes with a degraded result (exit 3, docs/cli.md).
    check(rc == 3, f"the executor finishes the run, degraded (exit {rc})")
    check(logger.wait(20) == 3, "the logger writes its outputs and exits, degraded")
    check(plant.wait(20) == 0, "the plant exits")

    rows = read_csv(os.path.join(out, "scheduler.csv"))
    t = [float(r["t"]) for r in rows]
    outcome = [r["outcome"] for r in rows]
    check(len(rows) == 200, f"all 200 FS invocations ran (got {len(rows)})")
    lost = next(i for i, o in enumerate(outcome) if o != "applied")
    back = next(i for i in range(lost, len(rows)) if outcome[i] == "applied")
    print(f"scheduler killed after its status at t = {killed_at:.2f} s; fallback from t = {t[lost]:.2f} s "
          f"(invocation {lost}); new scheduler started at t = {restart_at:.2f} s; control resumed at "
          f"t = {t[back]:.2f} s (invocation {back})")
    check(2.0 <= t[lost] <= 2.6, f"fallback starts just after the kill (t = {t[lost]:.2f} s)")
    check(all(o == "applied" for o in outcome[:lost]), "every command before the kill was applied")
    check(all(o == "no_answer" for o in outcome[lost:back]), "fallback until the new scheduler answers")
    check(restart_at - 0.05 <= t[back] <= restart_at + 1.5,
          f"control resumes within 1.5 s (virtual) of the restart at {restart_at:.2f} s (t = {t[back]:.2f} s)")
    check(all(o == "applied" for o in outcome[back:]), "and stays resumed to the end")
    # Fallback in overload: 2-3 s is 110 % load, so periods go to h_max.
    during = [r for r in rows[lost:back] if float(r["u_measured"]) > 0.85]
    check(all(abs(float(r["h_tau1"]) - 0.007) < 1e-12 and abs(float(r["h_tau2"]) - 0.007) < 1e-12 for r in during),
          f"overloaded fallback stretches periods to h_max ({len(during)} invocations)")
    events = open(os.path.join(out, "events.csv")).read()
    check("scheduler-1,lost: no heartbeat" in events, "the logger records the scheduler's loss")
    check("fallback at invocation" in events, "the logger records the fallback")
    summary = open(os.path.join(out, "summary.json")).read()
    check('"valid": false' in summary and "fallback" in summary, "summary.json says the result is degraded by the fallback")
    check(executor.wait(1) == 3 and second.p.poll() is None, "no process hangs; the new scheduler still serves")
