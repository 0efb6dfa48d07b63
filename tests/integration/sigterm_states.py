#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 11, point 4: every component honours SIGTERM within 1 s in every state.

For COMPONENT on VENDOR, each state below is set up on loopback (domain
DOMAIN), recognised by a line the component (or a peer) prints, and then the
component is sent SIGTERM: it must exit within 1 s with its documented code
(docs/cli.md): 130 for the executor and the logger, 0 for the plant and the
scheduler (servers: a stop is their normal end) and fbsched-watch, 143 for
fbsched-launch. Where a run had started, the logger's outputs must then say
`"complete": false` and hold whole CSV lines.

  peers       alone, waiting for its peers
  handshake   executor: its plant matched and never answers the start-up probe
  ready       waiting for a run (the plant, the scheduler; the logger once its
              readers matched every trace writer)
  lockstep    in a lockstep run paced at real time
  realtime    in a real-time run
  fallback    executor: the scheduler is frozen (SIGSTOP), the executor falls back
  stuck       executor: in a run whose job log a stuck reader holds
              (fbsched-test-slow-reader: 16 samples, one taken a second), once
              that reader has its first sample (the trace primer at the start)
  logger-end  executor: the run is over, the logger never confirms it
usage: sigterm_states.py BIN_DIR SOURCE_DIR DOMAIN VENDOR COMPONENT
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
from harness import Group, check  # noqa: E402

bin_dir, src, domain, vendor, component = sys.argv[1:6]
scenario = os.path.join(src, "deploy/scenarios/paper.yaml")
common = ["--scenario", scenario, "--dds-vendor", vendor, "--dds-domain", domain]
exe = lambda name: os.path.join(bin_dir, name)  # noqa: E731
CODE = {"executor": 130, "logger": 130, "plant": 0, "scheduler": 0, "watch": 0, "launch": 143}
STATES = {
    "executor": ["peers", "handshake", "lockstep", "realtime", "fallback", "stuck", "logger-end"],
    "logger": ["peers", "ready", "lockstep", "realtime"],
    "plant": ["ready", "lockstep", "realtime"],
    "scheduler": ["ready", "lockstep", "realtime"],
    "watch": ["lockstep"],
    "launch": ["lockstep", "realtime"],
}[component]


def argv(name, out=None, realtime=False, speed="1"):
    a = [exe("fbsched-" + name), *common, "--id", name]
    if name == "logger":
        a += ["--out", out]
    if name == "executor":
        a += ["--speed", speed, "--scheduler-timeout", "0.1"]
    if realtime and name in ("executor", "plant"):
        a += ["--mode", "realtime"]
    return a


def starts_with(prefix):
    return lambda line: line.startswith(prefix)


def check_outputs(out, state):
    summary = os.path.join(out, "summary.json")
    deadline = time.monotonic() + 10
    while not os.path.exists(summary) and time.monotonic() < deadline:
        time.sleep(0.05)
    check(os.path.exists(summary), f"{state}: the logger wrote summary.json")
    with open(summary) as f:
        s = json.load(f)
    check(s.get("complete") is False, f"{state}: summary.json says \"complete\": false (got {s.get('complete')!r})")
    with open(os.path.join(out, "trajectory.csv"), "rb") as f:
        data = f.read()
    check(data == b"" or data.endswith(b"\n"), f"{state}: trajectory.csv holds whole lines ({len(data)} bytes)")


def run_state(state):
    with Group() as g:
        out = os.path.join(g.tmp, "out")
        realtime = state == "realtime"
        run = state in ("lockstep", "realtime", "fallback", "stuck", "logger-end")
        if component == "launch":
            name = "realtime" if realtime else f"paper-{vendor}"
            a = [exe("fbsched-launch"), os.path.join(src, "deploy", name + ".yaml"), "--domain", domain, "--out", out]
            if not realtime:
                a += ["--set", "executor_speed=1"]
            victim = g.start("launch", a, env=dict(os.environ, FBSCHED_DDS_VENDOR=vendor))
            line = victim.wait_line(lambda l: "executor" in l and "running" in l, 40)
            check(line is not None, f"launch on {vendor} reaches state {state}: {victim.output()[-800:]!r}")
            time.sleep(0.5)
            return sigterm(g, victim, state, out)
        if state == "peers":
            victim = g.start(component, argv(component, out))
            line = victim.wait_line(starts_with("@status starting"), 30)
        elif state == "ready":
            if component == "logger":  # trace writers for it to match, no run
                g.start("mute-plant", [exe("fbsched-test-slow-reader"), "--dds-vendor", vendor, "--dds-domain",
                                       domain, "--role", "mute-plant"])
                g.start("executor", [*argv("executor"), "--peer-timeout", "60"])
            victim = g.start(component, argv(component, out))
            line = victim.wait_line(starts_with("@status ready"), 30)
        elif state == "handshake":
            mute = g.start("mute-plant", [exe("fbsched-test-slow-reader"), "--dds-vendor", vendor, "--dds-domain",
                                          domain, "--role", "mute-plant"])
            for name in ("logger", "scheduler"):
                g.start(name, argv(name, out))
            victim = g.start("executor", argv("executor"))
            line = mute.wait_line(starts_with("@request 0"), 30)  # a probe: the handshake
        elif state == "logger-end":
            g.start("mute-logger", [exe("fbsched-test-slow-reader"), "--dds-vendor", vendor, "--dds-domain", domain,
                                    "--role", "mute-logger"])
            for name in ("plant", "scheduler"):
                g.start(name, argv(name))
            victim = g.start("executor", argv("executor", speed="0"))
            line = victim.wait_line(starts_with("@status stopping"), 40)
            run = False  # no logger of ours: no outputs
        else:
            if state == "stuck":
                slow = g.start("slow-reader", [exe("fbsched-test-slow-reader"), "--dds-vendor", vendor,
                                               "--dds-domain", domain, "--topic", "job_events"])
            procs = {}
            for name in ("logger", "plant", "scheduler", "executor"):
                if name == component:
                    continue
                procs[name] = g.start(name, argv(name, out, realtime, speed="0" if state == "stuck" else "1"))
            if component == "watch":
                victim = g.start("watch", [exe("fbsched-watch"), "--dds-vendor", vendor, "--dds-domain", domain,
                                           "--expect", "logger,plant,scheduler,executor"])
            else:
                victim = g.start(component, argv(component, out, realtime, speed="0" if state == "stuck" else "1"))
            ex = procs.get("executor", victim)
            line = ex.wait_line(starts_with("@status running"), 40)
            if state == "fallback":
                os.kill(procs["scheduler"].p.pid, signal.SIGSTOP)
                line = ex.wait_line(lambda l: l.startswith("@status degraded") and "fallback" in l, 20)
            elif state == "stuck":
                # The job log goes out as the run goes, paced for the stuck reader.
                line = slow.wait_line(starts_with("@data fbsched/job_events"), 30)
        check(line is not None, f"{component} on {vendor} reaches state {state}: {victim.output()[-800:]!r}")
        if state not in ("stuck", "logger-end", "handshake"):
            time.sleep(1.0 if realtime else 0.3)  # well inside the state, not at its first line
        return sigterm(g, victim, state, out if run else None)


def sigterm(g, victim, state, out):
    t0 = time.monotonic()
    os.kill(victim.p.pid, signal.SIGTERM)
    rc = victim.wait(10)
    took = time.monotonic() - t0
    print(f"MEASURED {component} on {vendor}, state {state}: exit {rc} {took * 1000:.0f} ms after SIGTERM")
    if rc is None and shutil.which("gdb"):  # where it hangs, for the log
        bt = subprocess.run(["gdb", "-p", str(victim.p.pid), "-batch", "-ex", "thread apply all bt 15"],
                            capture_output=True, text=True, timeout=60)
        print(bt.stdout[-12000:])
    check(rc is not None, f"{component} exits after SIGTERM in state {state}")
    check(took <= 1.0, f"{component} honours SIGTERM within 1 s in state {state} (took {took:.3f} s)")
    check(rc == CODE[component], f"{component} exits {CODE[component]} after SIGTERM in state {state} (got {rc}): "
                                 f"{victim.output()[-600:]!r}")
    if out is not None:
        # The others end the run (the Group stops what is left); the logger's outputs say how far it got.
        for p in g.procs:
            if p is not victim and p.p.poll() is None and p.name != "logger":
                p.kill(signal.SIGTERM)
        for p in g.procs:
            if p.name == "scheduler" and p.p.poll() is None:
                p.kill(signal.SIGCONT)
        for p in g.procs:
            if p.name == "logger" and p.p.poll() is None:
                p.kill(signal.SIGTERM)
            p.wait(10)
        check_outputs(out, state)


only = sys.argv[6:]
for s in STATES:
    if not only or s in only:
        run_state(s)
