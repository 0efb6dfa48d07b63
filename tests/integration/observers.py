# SPDX-License-Identifier: Apache-2.0
"""Issue 12 point 6, late observers: the outside monitors of examples/monitor on a run.

usage: observers.py BIN SRC MODE DEPLOYMENT DOMAIN [MONITOR...]
  MONITOR: c (fbsched-monitor-c, Cyclone DDS) or cpp (fbsched-monitor-cpp, Fast DDS)
  MODE first:   the monitors start first, the run waits for them (--wait-for-observers, paced),
                and every sample of every topic reaches each of them: the counts equal
                the run's totals in summary.json and the logger's outputs.
  MODE late:    one monitor joins after the run started (executor paced at real time):
                it still gets the run start, its parameters and every component's status
                (transient-local), and the run's end.
Every run is in its own partition fbsched.run.<run id> (issue 10): in MODE first the launcher
and the monitors are given the run id (--run-id); in MODE late the launcher generates it and the
monitor reads with its default, the pattern fbsched.run.* (any run on the domain).
  MODE missing: --wait-for-observers 1 and no monitor: the run does not start, and the
                launcher fails naming the missing observer.
"""
import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import Group, check, read_csv  # noqa: E402

BIN, SRC, MODE, DEPLOYMENT, DOMAIN = sys.argv[1:6]
MONITORS = sys.argv[6:]
COMPONENTS = ["plant", "executor", "scheduler", "logger"]
LOOPS = 2  # deploy/scenarios/paper.yaml: two control loops (tau1, tau2), one other task


def monitor_env():
    """The vendors' loopback configurations that fbsched ships (BRIEF §6)."""
    env = dict(os.environ)
    env.pop("FBSCHED_DDS_DOMAIN", None)
    env["CYCLONEDDS_URI"] = f"file://{SRC}/deploy/dds/cyclonedds-loopback.xml"
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = f"{SRC}/deploy/dds/fastdds-loopback.xml"
    return env


RUN_ID = f"observers-{DOMAIN}"


def start_monitor(g, kind, *extra):
    return g.start(f"monitor-{kind}", [f"{BIN}/fbsched-monitor-{kind}", "--domain", DOMAIN,
                                       "--timeout", "90", *extra], monitor_env())


def finish(proc, timeout):
    """Exit status, once the process ended and all of its output was read."""
    rc = proc.wait(timeout)
    if rc is not None:
        proc._t.join(5)
    return rc


def parse(out):
    """The monitor's report: samples and probes per topic, entries, components."""
    topics, entries, comps, start = {}, {}, {}, None
    for line in out.splitlines():
        w = line.split()
        if len(w) == 6 and w[0] == "topic" and w[2] == "samples" and w[4] == "probes":
            topics[w[1]] = (int(w[3]), int(w[5]))
        elif len(w) == 3 and w[0] in ("entries", "newest"):
            entries[w[0] + " " + w[1]] = int(w[2])
        elif len(w) == 8 and w[0] == "component":
            comps[w[1]] = {"statuses": int(w[3]), "heartbeats": int(w[5]), "last": w[7]}
        elif line.startswith("monitor: run '") and " started by executor " in line:
            start = line
    return topics, entries, comps, start


def launch(g, out, *extra):
    return g.start("launch", [f"{BIN}/fbsched-launch", f"{SRC}/deploy/{DEPLOYMENT}.yaml", "--domain", DOMAIN,
                              "--out", out, *extra])


def check_components(name, comps):
    for c in COMPONENTS:
        check(c in comps and comps[c]["statuses"] >= 1,
              f"{name}: a status of component {c} arrived ({comps.get(c)})")
        check(comps[c]["last"] == "stopped", f"{name}: the last status of {c} is stopped ({comps[c]['last']})")


def first(g):
    out = os.path.join(g.tmp, "run")
    mons = [start_monitor(g, m, "--run-id", RUN_ID) for m in MONITORS]
    for m in mons:
        line = m.wait_line(lambda s: s.startswith("monitor: listening"), 20)
        check(line is not None and f"partition fbsched.run.{RUN_ID}," in line,
              f"{m.name} is listening in the run's partition: {line}")
    t0 = time.monotonic()
    # Paced at real time (4 s): at full lockstep speed on a loaded machine, a writer that a
    # monitor has not discovered yet when it starts writing can block past its max_blocking
    # (1 s) and fail the run (docs/topics.md, "Integrate with fbsched").
    run = launch(g, out, "--run-id", RUN_ID, "--wait-for-observers", str(len(mons)), "--set", "executor_speed=1",
                 "--quiet")
    rc = finish(run, 150)
    check(rc == 0, f"fbsched-launch --wait-for-observers {len(mons)} exited 0 (got {rc})")
    print(f"wall time of the run with {len(mons)} monitors: {time.monotonic() - t0:.2f} s")
    summary = json.load(open(os.path.join(out, "summary.json")))
    inv = summary["scheduler"]["invocations"]
    check(inv == 200, f"the run made 200 FS invocations ({inv})")
    tasks = {t["name"]: t for t in summary["tasks"]}
    released = tasks["tau1"]["jobs"] + tasks["tau2"]["jobs"]
    completed = tasks["tau1"]["completed"] + tasks["tau2"]["completed"]
    windows = len(read_csv(os.path.join(out, "utilisation.csv")))
    job_events = len(read_csv(os.path.join(out, "jobs.csv")))
    grid = len(read_csv(os.path.join(out, "trajectory.csv")))
    decisions = len(read_csv(os.path.join(out, "scheduler.csv")))
    check(decisions == inv, f"scheduler.csv has one row per invocation ({decisions})")
    for m in mons:
        rc = finish(m, 30)
        check(rc == 0, f"{m.name} exited 0 (got {rc}): the run's end and every announced sample arrived")
        topics, entries, comps, start = parse(m.output())
        check(len(topics) == 13, f"{m.name} counted 13 topics ({len(topics)})")
        check(start is not None and f"run '{RUN_ID}' " in start and "horizon 4 s" in start,
              f"{m.name} got the run start of run {RUN_ID}: {start}")

        def real(t):
            n, p = topics[t]
            return n - p

        want = {
            "fbsched/time_control": (2, 0),
            "fbsched/true_execution_times": (0, 0),  # only for the ideal policy
        }
        for t, v in want.items():
            check(topics[t] == v, f"{m.name}: {t} samples, probes {topics[t]} == {v}")
        # Each trace writer's primer (wire::kPrimerSeq) may reach a monitor or not: a Cyclone
        # reader may drop it, which is what it is for (docs/topics.md); at most one each.
        for t, n in (("fbsched/invocation_record", inv),
                     ("fbsched/job_statistics", windows + 1)):  # one per window, then the totals
            check(real(t) == n and topics[t][1] <= 1,
                  f"{m.name}: {t} samples, probes {topics[t]}: {n} besides at most one primer")
        check(topics["fbsched/job_events"][1] <= 1 and topics["fbsched/plant_trace"][1] <= 1,
              f"{m.name}: at most one primer on job_events {topics['fbsched/job_events']} and "
              f"plant_trace {topics['fbsched/plant_trace']}")
        # Batches are numbered from 0: as many as the newest number + 1 means none is missing.
        batches = real("fbsched/job_events")
        check(batches == entries["newest fbsched/job_events"] + 1 and batches >= math.ceil(job_events / 256),
              f"{m.name}: job-event batches 0..{batches - 1}, none missing")
        check(topics["fbsched/plant_trace"][0] >= LOOPS * math.ceil(grid / 256),
              f"{m.name}: plant trace blocks {topics['fbsched/plant_trace']} (at most 256 points each)")
        check(entries["entries fbsched/job_events"] == job_events,
              f"{m.name}: job events {entries['entries fbsched/job_events']} == rows of jobs.csv {job_events}")
        check(entries["entries fbsched/plant_trace"] == LOOPS * grid,
              f"{m.name}: plant trace points {entries['entries fbsched/plant_trace']} == {LOOPS} x {grid} grid points")
        # Keep-last 1 at the writer (a late executor or scheduler needs only the newest):
        # every reader gets the newest of each executor, but a monitor that acknowledges
        # later than the scheduler may miss older ones. Every decision is in
        # fbsched/invocation_record, checked above.
        # The executor's own probes come after the observers matched its writers (>= 1); the
        # answers come from the plant's and the scheduler's writers, which it cannot check.
        for t in ["fbsched/utilisation_report", "fbsched/period_command"]:
            newest = entries["newest " + t]
            probes_ok = topics[t][1] >= 1 or t == "fbsched/period_command"
            check(newest == inv and 1 <= real(t) <= inv and probes_ok,
                  f"{m.name}: {t} {topics[t]}: the newest (seq {newest}) == {inv}, at most {inv} "
                  "besides the start-up probes")
        for t in ["fbsched/plant_sample_request", "fbsched/plant_output"]:
            check(real(t) == released and (topics[t][1] >= 1 or t == "fbsched/plant_output"),
                  f"{m.name}: {t} {topics[t]}: one per control job released ({released}) besides probes")
        # Each actuation rides on its loop's next sample request (docs/topics.md): only the
        # actuations of jobs that finished after their loop's last request go alone, one per
        # completed job that no later request carried: completed - requests + one per loop.
        alone = completed - released + LOOPS
        check(real("fbsched/actuator_command") == alone,
              f"{m.name}: fbsched/actuator_command {topics['fbsched/actuator_command']}: the {alone} "
              f"actuations no request carried ({completed} jobs completed, {released} requests) besides probes")
        check_components(m.name, comps)
        for c in COMPONENTS:
            check(comps[c]["heartbeats"] >= 1, f"{m.name}: heartbeats of {c} arrived ({comps[c]['heartbeats']}; "
                  "best-effort, so not counted exactly)")


def late(g):
    out = os.path.join(g.tmp, "run")
    # Paced at real time, the 4-s run is still running when the monitor joins.
    run = launch(g, out, "--set", "executor_speed=1")
    log = os.path.join(out, "logs", "executor.log")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and run.p.poll() is None:
        if os.path.exists(log) and "@status running" in open(log).read():
            break
        time.sleep(0.05)
    check(os.path.exists(log) and "@status running" in open(log).read(), "the executor started the run")
    time.sleep(0.5)  # well after the run start
    m = start_monitor(g, MONITORS[0], "--late")
    rc = finish(m, 60)
    check(rc == 0, f"{m.name} --late exited 0 (got {rc})")
    check(run.wait(60) == 0, "the run succeeded")
    # The launcher generated the run id (in summary.json); the monitor read every run's partition.
    run_id = json.load(open(os.path.join(out, "summary.json")))["provenance"]["run_id"]
    check(isinstance(run_id, str) and run_id.startswith("r"), f"the launcher generated the run id ({run_id})")
    check("partition fbsched.run.*," in m.output(), f"{m.name} read with the pattern fbsched.run.*")
    topics, _, comps, start = parse(m.output())
    check(start is not None and f"run '{run_id}' " in start and "horizon 4 s" in start,
          f"{m.name}, started 0.5 s after the executor said running, got the run start of run {run_id} "
          f"and its parameters published before it joined: {start}")
    inv = topics["fbsched/invocation_record"][0]
    check(0 < inv < 200, f"{m.name} joined late indeed: {inv} of the 200 invocation records (volatile)")
    check(topics["fbsched/time_control"][0] == 2, f"{m.name}: run start and run end ({topics['fbsched/time_control']})")
    check_components(m.name, comps)


def missing(g):
    # A copy of the deployment whose executor waits 3 s for its peers.
    text = open(f"{SRC}/deploy/{DEPLOYMENT}.yaml").read()
    text = text.replace("scenario: scenarios/", f"scenario: {SRC}/deploy/scenarios/")
    text = text.replace('--speed, "${executor_speed}"]', '--speed, "${executor_speed}", --peer-timeout, "3"]')
    check("--peer-timeout" in text, "the deployment copy sets the executor's --peer-timeout 3")
    dep = os.path.join(g.tmp, f"{DEPLOYMENT}.yaml")
    open(dep, "w").write(text)
    run = g.start("launch", [f"{BIN}/fbsched-launch", dep, "--domain", DOMAIN, "--out", os.path.join(g.tmp, "run"),
                             "--wait-for-observers", "1", "--quiet"])
    rc = finish(run, 60)
    check(rc == 1, f"fbsched-launch --wait-for-observers 1 without a monitor exits 1 (got {rc})")
    log = open(os.path.join(g.tmp, "run", "logs", "executor.log")).read()
    text = run.output() + log
    check("no 1 outside observer (readers of fbsched/time_control" in text and "within 3 s" in text,
          "the failure names the missing observer and the timeout")
    # The logger writes its summary as the run goes (crash-safe outputs): a run that never
    # started leaves one that says it is incomplete, or none.
    path = os.path.join(g.tmp, "run", "summary.json")
    complete = json.load(open(path)).get("complete") if os.path.exists(path) else False
    check(complete is False, f"no complete run was recorded (summary.json complete: {complete})")


with Group() as g:
    {"first": first, "late": late, "missing": missing}[MODE](g)
print("PASS")
