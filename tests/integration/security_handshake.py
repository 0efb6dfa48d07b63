#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Why `fbsched security init` orders the subjects in a mixed deployment (docs/security.md).

Identities made for the swapped vendors (Cyclone processes get Fast DDS-ordered
subjects and the other way round) make the Fast DDS participants start every
cross-vendor handshake, with DH+MODP, whose public key Cyclone DDS 0.10 cannot
decode: the exact failure is in the Cyclone processes' logs and the run never
starts. The same deployment with identities made for its own vendors is
security.attacks.paper-mixed.
usage: security_handshake.py BIN_DIR SOURCE_DIR DOMAIN
"""
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check  # noqa: E402

bin_dir, src, domain = sys.argv[1:4]
src = os.path.abspath(src)
dep = os.path.join(src, "deploy", "paper-mixed-secure.yaml")
with Group() as g:
    text = open(dep).read()
    swapped = text.replace("vendor: fastdds", "vendor: @").replace("vendor: cyclonedds", "vendor: fastdds") \
                  .replace("vendor: @", "vendor: cyclonedds")
    swapped = swapped.replace("scenario: scenarios/paper.yaml",
                              "scenario: " + os.path.join(src, "deploy", "scenarios", "paper.yaml"))
    check(swapped != text, "a copy of paper-mixed-secure with the vendors swapped")
    swapped_file = os.path.join(g.tmp, "swapped.yaml")
    open(swapped_file, "w").write(swapped)
    sec = os.path.join(g.tmp, "sec")
    r = subprocess.run([os.path.join(bin_dir, "fbsched"), "security", "init", sec, swapped_file],
                       capture_output=True, text=True, timeout=60)
    made = r.returncode == 0 and "identity scheduler (scheduler, fastdds)" in r.stdout
    check(made, "identities made for the swapped vendors" + ("" if made else ": " + r.stderr[-300:]))
    out = os.path.join(g.tmp, "dist")
    launch = g.start("launch", [os.path.join(bin_dir, "fbsched-launch"), dep, "--domain", domain, "--out", out,
                                "--security-dir", sec, "--quiet", "--timeout", "8"])
    rc = launch.wait(60)
    check(rc not in (0, None), f"the run does not complete (launcher exit {rc})")
    logs = "".join(open(os.path.join(out, "logs", n + ".log")).read() for n in ("scheduler", "logger"))
    m = re.search(r"Begin handshake reply failed: Failed to convert octet sequence to ASN1 integer", logs)
    check(m is not None, "Cyclone cannot decode Fast DDS's DH+MODP public key: " +
          (m.group(0) if m else logs[-500:]))
    # The logger keeps its summary on disk as the run goes (crash-safe outputs): a run that
    # never started leaves one that says it is incomplete, or none.
    summary = os.path.join(out, "summary.json")
    complete = json.load(open(summary)).get("complete") if os.path.exists(summary) else False
    check(complete is False, f"no complete results were written (summary.json complete: {complete})")
