#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 6: the paper run in real time (speed 1) completes, its tracking error
is within the stated tolerance of lockstep, and decision latency is recorded.
usage: realtime.py BIN_DIR SOURCE_DIR DOMAIN VENDOR
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check, read_csv  # noqa: E402

LOCKSTEP_MEAN_ERROR = 0.508e-3  # ffs, r = 0.1, seed 1 (docs/results.md)
TOLERANCE = 2.0                 # issue 13; docs/realtime.md: 1.00-1.06x with the 2-ms actuation lead

bin_dir, src, domain, vendor = sys.argv[1:5]
with Group() as g:
    out = os.path.join(g.tmp, "rt")
    launch = g.start("launch", [os.path.join(bin_dir, "fbsched-launch"), os.path.join(src, "deploy/realtime.yaml"),
                                "--domain", domain, "--dds-vendor", vendor, "--out", out])
    rc = launch.wait(90)
    # Exit 3: the run completed, but real time did not hold and it says so (docs/realtime.md).
    check(rc in (0, 3), f"the real-time run completes on {vendor} (exit {rc})")
    s = json.load(open(os.path.join(out, "summary.json")))
    e = s["error"]["mean"]
    print(f"real-time mean tracking error {e * 1e3:.3f} mm against lockstep {LOCKSTEP_MEAN_ERROR * 1e3:.3f} mm "
          f"({e / LOCKSTEP_MEAN_ERROR:.2f}x); verdict {s['verdict']['kind']} {s['verdict']['reason']}")
    check(s["valid"] == (rc == 0), "exit code and summary agree on the verdict")
    if rc == 3:
        check(s["verdict"]["kind"] == "degraded" and "real time not held" in s["verdict"]["reason"] or
              "fallback" in s["verdict"]["reason"], "a degraded run names the bound it passed")
    else:
        check(e <= TOLERANCE * LOCKSTEP_MEAN_ERROR, f"mean error within {TOLERANCE:g}x of lockstep")
    check(s["scheduler"]["invocations"] == 200, "all 200 FS invocations ran")
    lat = [float(r["latency_s"]) for r in read_csv(os.path.join(out, "executor", "latency.csv"))]
    lat.sort()
    check(len(lat) >= 190, f"decision latency recorded for {len(lat)} commands")
    print(f"decision latency p50 {lat[len(lat) // 2] * 1e6:.0f} us, max {lat[-1] * 1e6:.0f} us")
    check(0 < lat[len(lat) // 2] < 0.02, "median latency is below one T_FS")
    fleet = read_csv(os.path.join(out, "executor", "fleet.csv"))
    check(len(fleet) == 1 and int(fleet[0]["reports"]) == 200, "the executor's record is written")
