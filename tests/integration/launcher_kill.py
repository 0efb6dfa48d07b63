#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 5: killing any one component makes fbsched-launch stop the rest and
exit non-zero, naming the component; no process is left behind.
usage: launcher_kill.py BIN_DIR SOURCE_DIR DOMAIN VICTIM
"""
import os
import re
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check  # noqa: E402

bin_dir, src, domain, victim = sys.argv[1:5]
with Group() as g:
    launch = g.start("launch", [os.path.join(bin_dir, "fbsched-launch"),
                                os.path.join(src, "tests/integration/data/slow.yaml"),
                                "--domain", domain, "--out", os.path.join(g.tmp, "out")])
    pids = {}
    # The executor is paced at real time: wait until it runs, then kill the victim.
    line = launch.wait_line(lambda l: re.search(r"executor \(pid \d+\): running", l) is not None, 40)
    check(line is not None, "the run starts")
    for l in launch.output().splitlines():
        m = re.search(r"(\w+) \(pid (\d+)\)", l)
        if m:
            pids[m.group(1)] = int(m.group(2))
    check(victim in pids, f"the launcher shows {victim}'s pid")
    time.sleep(0.5)
    os.kill(pids[victim], 9)
    rc = launch.wait(30)
    check(rc is not None and rc != 0, f"fbsched-launch exits non-zero (got {rc})")
    out = launch.output()
    check(re.search(rf"component '{victim}' \(pid {pids[victim]}\) was killed by signal 9", out) is not None,
          f"the launcher names '{victim}' and why")
    time.sleep(0.2)
    for name, pid in pids.items():
        try:
            os.kill(pid, 0)
            alive = True
        except ProcessLookupError:
            alive = False
        check(not alive, f"{name} (pid {pid}) is gone")
