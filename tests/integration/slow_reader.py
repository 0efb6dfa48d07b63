#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 11, point 4: a stuck third-party reader cannot take a run down.

A reader with the documented reliable keep-all QoS (docs/topics.md, "QoS of a
reader") that holds at most 16 samples per instance and takes one a second
(fbsched-test-slow-reader) subscribes to TOPIC before a lockstep run of the
paper's deployment on VENDOR starts. The run must complete (exit 0) within
the test's bound, byte-equal to `fbsched simulate`, and the slow reader must
have matched the topic's writer (so the test cannot pass by missing it).
usage: slow_reader.py BIN_DIR SOURCE_DIR DOMAIN VENDOR TOPIC
"""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check  # noqa: E402

bin_dir, src, domain, vendor, topic = sys.argv[1:6]
exe = lambda name: os.path.join(bin_dir, name)  # noqa: E731
deployment = os.path.join(src, "deploy", f"paper-{vendor}.yaml")

with Group() as g:
    dist, ref = os.path.join(g.tmp, "dist"), os.path.join(g.tmp, "ref")
    slow = g.start("slow-reader", [exe("fbsched-test-slow-reader"), "--dds-vendor", vendor, "--dds-domain", domain,
                                   "--topic", topic, "--max-samples", "16", "--take-period", "1",
                                   "--run-id", f"slow{domain}"])  # in the run's partition (issue 10)
    time.sleep(0.5)  # its participant is up before the run's
    t0 = time.monotonic()
    launch = g.start("launch", [exe("fbsched-launch"), deployment, "--domain", domain, "--out", dist,
                                "--run-id", f"slow{domain}", "--set", "policy=ffs", "--set", "noise=0.1", "--quiet"])
    rc = launch.wait(90)
    wall = time.monotonic() - t0
    print(f"run on {vendor} with a stuck reader of {topic}: exit {rc} in {wall:.2f} s")
    check(rc == 0, f"the run completes with a stuck reader of fbsched/{topic} on {vendor} (exit {rc}): "
                   f"{launch.output()[-1500:]}")
    check(slow.wait_line(lambda l: l.startswith(f"@matched fbsched/{topic} ") and not l.endswith(" 0"), 1)
          is not None, f"the slow reader matched the writer of fbsched/{topic}")
    subprocess.run([exe("fbsched"), "simulate", os.path.join(src, "deploy/scenarios/paper.yaml"), "--policy", "ffs",
                    "--noise", "0.1", "--out", ref, "--quiet"], check=True)
    same = subprocess.run([os.path.join(os.path.dirname(__file__), "same_outputs.sh"), ref, dist],
                          capture_output=True, text=True)
    print(same.stdout, end="")
    check(same.returncode == 0, f"the run's outputs are the bytes of fbsched simulate ({vendor}, stuck {topic})")
