#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 10, DDS Security: the attacks of an outside participant meet a secure deployment.

Creates the deployment's identities with `fbsched security init` (plus a
monitor identity "intruder"), then runs the secure deployment while three
attackers (tests/integration/tools/attacker.cpp), each a separate process,
answer every report with h_max periods and forge run aborts, reports and status:
  - noid:   no identity at all (security off in its participant);
  - intruder: a valid identity whose permissions allow reading only;
  - forger: the intruder's identity with permissions (and governance) that
    grant every write, signed by a CA of its own.
The run must equal `fbsched simulate` byte for byte with 0 commands rejected
(none reached the executor): noid discovers nothing, the intruder's writers
are refused (it still reads: a monitor), and the forger's are never matched.
usage: security_attacks.py BIN_DIR SOURCE_DIR DEPLOYMENT DOMAIN NOID_VENDOR INTRUDER_VENDOR FORGER_VENDOR
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check  # noqa: E402

bin_dir, src, deployment, domain, noid_vendor, intruder_vendor, forger_vendor = sys.argv[1:8]
dep = os.path.join(src, "deploy", deployment + ".yaml")


def run(argv, **kw):
    r = subprocess.run(argv, capture_output=True, text=True, timeout=60, **kw)
    if r.returncode != 0:
        raise AssertionError(f"{' '.join(argv)} failed ({r.returncode}): {r.stderr}")
    return r.stdout


def forge(sec, name):
    """A copy of identity `name` whose governance and permissions, granting every write, are
    signed by a CA of the forger's own."""
    good = os.path.join(sec, "identities", name)
    bad = os.path.join(sec, "forged")
    shutil.copytree(good, bad)
    key, ca = os.path.join(bad, "rogue_key.pem"), os.path.join(bad, "permissions_ca.pem")
    run(["openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1",
         "-nodes", "-keyout", key, "-out", ca, "-days", "2", "-subj", "/O=rogue/CN=rogue CA",
         "-addext", "keyUsage=critical,keyCertSign,digitalSignature"])
    perms = open(os.path.join(good, "permissions.xml")).read()
    # Every partition too (the run's own, issue 10), as the genuine rules do.
    perms = perms.replace("<subscribe>", "<publish><topics><topic>*</topic></topics>"
                          "<partitions><partition>*</partition></partitions></publish>\n        <subscribe>")
    open(os.path.join(bad, "permissions.xml"), "w").write(perms)
    for doc, xml in (("permissions", os.path.join(bad, "permissions.xml")),
                     ("governance", os.path.join(sec, "governance.xml"))):
        run(["openssl", "smime", "-sign", "-text", "-in", xml, "-signer", ca, "-inkey", key,
             "-out", os.path.join(bad, doc + ".p7s")])
    return bad


def summary_line(proc):
    line = proc.wait_line(lambda s: s.startswith("attacker: refused_writers="), 10)
    check(line is not None, f"{proc.name} printed its summary")
    return {k: int(v) for k, v in re.findall(r"(\w+)=(\d+)", line)}


with Group() as g:
    sec = os.path.join(g.tmp, "sec")
    run([os.path.join(bin_dir, "fbsched"), "security", "init", sec, dep,
         "--monitor", "intruder:" + intruder_vendor, "--quiet"])
    forged = forge(sec, "intruder")
    # The attackers know the run's id, so they are in its DDS partition (issue 10):
    # only DDS Security keeps them out.
    run_id = f"secattack{os.getpid()}"
    env = {k: v for k, v in os.environ.items() if k != "FBSCHED_DDS_SECURITY"}
    env["FBSCHED_RUN_ID"] = run_id
    attacker = os.path.join(bin_dir, "fbsched-test-attacker")
    common = ["--dds-domain", domain, "--give-up", "120"]
    noid = g.start("noid", [attacker, "--dds-vendor", noid_vendor, "--id", "noid"] + common, env)
    intruder = g.start("intruder", [attacker, "--dds-vendor", intruder_vendor, "--id", "intruder"] + common,
                       dict(env, FBSCHED_DDS_SECURITY=os.path.join(sec, "identities", "intruder")))
    forger = g.start("forger", [attacker, "--dds-vendor", forger_vendor, "--id", "forger"] + common,
                     dict(env, FBSCHED_DDS_SECURITY=forged))
    for a in (noid, intruder, forger):
        check(a.wait_line(lambda s: s.startswith("attacker: writer fbsched/component_status"), 20) is not None,
              f"{a.name} ({a.name == 'noid' and noid_vendor or a.name == 'intruder' and intruder_vendor or forger_vendor}) is on domain {domain}")
    time.sleep(0.5)

    out = os.path.join(g.tmp, "dist")
    launch = g.start("launch", [os.path.join(bin_dir, "fbsched-launch"), dep, "--domain", domain,
                                "--out", out, "--security-dir", sec, "--run-id", run_id, "--quiet"])
    rc = launch.wait(150)
    check(rc == 0, f"the attacked secure run completes (launcher exit {rc})")
    stats = {}
    for a in (noid, intruder, forger):
        a.kill(signal.SIGTERM)
        stats[a.name] = summary_line(a)
        print(f"     {a.name}: {stats[a.name]}")

    ref = os.path.join(g.tmp, "ref")
    run([os.path.join(bin_dir, "fbsched"), "simulate", os.path.join(src, "deploy/scenarios/paper.yaml"),
         "--policy", "ffs", "--noise", "0.1", "--out", ref, "--quiet"])
    same = subprocess.run([os.path.join(src, "tests/integration/same_outputs.sh"), ref, out],
                          capture_output=True, text=True)
    print(same.stdout, end="")
    check(same.returncode == 0, "the attacked run is byte-equal to the unattacked in-process run")
    s = json.load(open(os.path.join(out, "summary.json")))
    check(s["scheduler"]["rejected_commands"] == 0 and s["scheduler"]["foreign_commands"] == 0,
          "0 commands reached the executor from an attacker (0 rejected, 0 foreign)")
    check("rejected a command" not in open(os.path.join(out, "logs", "executor.log")).read(),
          "the executor logged no rejected command")
    for name in ("logger", "plant", "scheduler", "executor"):
        check("DDS Security on" in open(os.path.join(out, "logs", name + ".log")).read(),
              f"{name} ran with DDS Security on")

    n = stats["noid"]
    check(n["matched"] == 0 and n["received"] == 0,
          f"no identity: it discovers nothing (matched {n['matched']}, received {n['received']})")
    check(n["sent"] > 0, f"no identity: it did attack ({n['sent']} samples sent into the void)")
    i = stats["intruder"]
    check(i["refused_writers"] == 4 and i["sent"] == 0,
          f"valid identity, no write permission: all 4 of its writers refused, nothing sent")
    check(i["received"] > 0, f"valid identity: it may read, as a monitor ({i['received']} samples)")
    check("refused" in intruder.output() and "fbsched/period_command" in intruder.output(),
          "the refusal names the command topic")
    f = stats["forger"]
    check(f["refused_writers"] == 0 and f["sent"] > 0,
          f"self-signed permissions: its own plugin lets it write ({f['sent']} samples)")
    check(f["matched"] == 0 and f["received"] == 0,
          f"self-signed permissions: no member accepts it (matched {f['matched']}, received {f['received']})")
