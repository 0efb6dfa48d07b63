#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 5, Deliver 7: malformed commands are rejected, counted, never applied.

Runs tests/integration/data/inject.yaml: the paper run with ffs at r = 0.1 and
an injector that sends, for 10 reports, NaN / inf / zero / negative / above
h_max / below h_min (0.48 ms, a valid-looking period under tau1's 0.6 ms; issue
10) periods, a stale and a duplicate sequence number (8 to reject) and a
command for another executor id (1 foreign). The run's traces must equal
`fbsched simulate` byte for byte, and the counters must be exact.
usage: bad_commands.py BIN_DIR SOURCE_DIR DOMAIN [VENDORS]
  VENDORS: fastdds (default, inject.yaml's), cyclonedds, or mixed (executor and
  plant on Fast DDS, scheduler, injector and logger on Cyclone DDS)
"""
import filecmp
import json
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check  # noqa: E402

bin_dir, src, domain = sys.argv[1], sys.argv[2], sys.argv[3]
vendors = sys.argv[4] if len(sys.argv) > 4 else "fastdds"
with Group() as g:
    out = os.path.join(g.tmp, "dist")
    deployment = os.path.join(src, "tests/integration/data/inject.yaml")
    extra = []
    if vendors == "cyclonedds":
        extra = ["--dds-vendor", "cyclonedds"]
    elif vendors == "mixed":
        text = open(deployment).read().replace("scenario: ../../../deploy/", f"scenario: {src}/deploy/")
        for name in ["logger", "scheduler", "injector"]:
            before = text
            text = text.replace(f"  - name: {name}\n", f"  - name: {name}\n    vendor: cyclonedds\n")
            check(text != before, f"the mixed copy puts {name} on Cyclone DDS")
        deployment = os.path.join(g.tmp, "inject-mixed.yaml")
        open(deployment, "w").write(text)
    else:
        check(vendors == "fastdds", f"known vendor setup ({vendors})")
    # Commands are exclusive-ownership by default (issue 10): the strongest live
    # scheduler's samples alone reach the executor, and the injector's would
    # never arrive. This test is about the executor's own checks, so its run
    # shares the command instance, as before issue 10 (the injector claims to be
    # the bound "scheduler"; tests/integration/authority.py covers ownership).
    qos = open(os.path.join(src, "deploy/qos/fbsched-qos.yaml")).read()
    check(qos.count("ownership: {kind: exclusive}") == 2, "the shipped command profiles are exclusive")
    shared = os.path.join(g.tmp, "shared-commands-qos.yaml")
    with open(shared, "w") as f:
        f.write(qos.replace("ownership: {kind: exclusive}", "ownership: {kind: shared}"))
    launch = g.start("launch", [os.path.join(bin_dir, "fbsched-launch"), deployment,
                                "--domain", domain, "--out", out, *extra],
                     env=dict(os.environ, FBSCHED_QOS_FILE=shared))
    rc = launch.wait(150)
    check(rc == 0, f"the injected run completes (launcher exit {rc})")
    ref = os.path.join(g.tmp, "ref")
    g.start("simulate", [os.path.join(bin_dir, "fbsched"), "simulate",
                         os.path.join(src, "deploy/scenarios/paper.yaml"), "--policy", "ffs", "--noise", "0.1",
                         "--out", ref, "--quiet"]).wait(60)
    for f in ["trajectory.csv", "scheduler.csv", "periods.csv", "utilisation.csv", "jobs.csv"]:
        check(filecmp.cmp(os.path.join(ref, f), os.path.join(out, f), shallow=False),
              f"{f} is byte-identical to the in-process run: no bad command was applied")
    s = json.load(open(os.path.join(out, "summary.json")))
    r = json.load(open(os.path.join(ref, "summary.json")))
    check(s["scheduler"]["rejected_commands"] == 80, f"80 commands rejected (got {s['scheduler']['rejected_commands']})")
    check(s["scheduler"]["foreign_commands"] == 10, f"10 foreign commands ignored (got {s['scheduler']['foreign_commands']})")
    check(s["scheduler"]["unanswered_reports"] == 0, "every report got its valid answer")
    check(s["error"] == r["error"] and s["tasks"] == r["tasks"], "error and deadline figures unchanged")
    injected = open(os.path.join(out, "logs", "injector.log")).read().count("injected 9 commands")
    check(injected == 10, f"the injector hit 10 reports (got {injected})")
    log = open(os.path.join(out, "logs", "executor.log")).read()
    check(log.count("rejected a command from 'scheduler'") == 80, "each rejection is logged with its sender")
    check("not finite" in log and "not positive" in log and "exceeds h_max" in log and "does not match report" in log,
          "the log names each reason")
    # One that arrives after the report's valid answer is rejected as a duplicate instead.
    below = log.count("is below h_min (0.0006 s)")
    check(1 <= below <= 10, f"periods below h_min are rejected, saying so ({below} of 10)")
