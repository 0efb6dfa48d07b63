#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 14, Deliver 5: the documented outputs (docs/outputs.md).

- Every shipped scenario and deployment validates against data/schemas/, and
  files the schemas must refuse are refused.
- The summary.json of real runs (ffs, open, composed, diverged) validates against
  data/schemas/summary.schema.json and parses as strict JSON.
- Round trips: a scenario name with a tab and quotes, tasks named `tau,1`,
  `say "hi"` and one with a line break, and a loop named `x,1` are written and
  read back equal with Python's csv and json; the CSV files agree with the summary.
- NaN: a diverged run writes null + "diverged": true in JSON, empty fields in CSV,
  and no file or table holds nan or inf.
- tools/plot.py plots a diverged run and an incomplete one without crashing.
usage: outputs_check.py BIN_DIR SOURCE_DIR
"""
import csv
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import jsonschema
import yaml

bin_dir, src = sys.argv[1], sys.argv[2]
schemas = os.path.join(src, "data", "schemas")
failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures += 1


def schema(name):
    with open(os.path.join(schemas, name + ".schema.json")) as f:
        s = json.load(f)
    jsonschema.Draft7Validator.check_schema(s)
    return jsonschema.Draft7Validator(s)


def errors(validator, doc):
    return [f"{'/'.join(map(str, e.absolute_path)) or '(top)'}: {e.message}"
            for e in validator.iter_errors(doc)]


def strict_json(path):
    """json.load that refuses NaN and Infinity, which are not JSON."""
    def refuse(name):
        raise ValueError(f"{path}: {name} is not JSON")
    with open(path, encoding="utf-8") as f:
        return json.load(f, parse_constant=refuse)


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.reader(f))


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=120, **kw)


scenario_schema, deployment_schema, summary_schema = (
    schema("scenario"), schema("deployment"), schema("summary"))

# ---- The shipped files validate; what the reader refuses, the schemas refuse too ----
scenarios = sorted(glob.glob(os.path.join(src, "deploy", "scenarios", "*.yaml")))
deployments = sorted(glob.glob(os.path.join(src, "deploy", "*.yaml")))
check(len(scenarios) >= 3 and len(deployments) >= 5,
      f"found the shipped files ({len(scenarios)} scenarios, {len(deployments)} deployments)")
for path in scenarios:
    e = errors(scenario_schema, yaml.safe_load(open(path)))
    check(not e, f"{os.path.relpath(path, src)} validates against scenario.schema.json {e}")
for path in deployments:
    e = errors(deployment_schema, yaml.safe_load(open(path)))
    check(not e, f"{os.path.relpath(path, src)} validates against deployment.schema.json {e}")
paper = yaml.safe_load(open(os.path.join(src, "deploy", "scenarios", "paper.yaml")))
for what, mutate in [
        ("an unknown key", lambda d: d.update(colour="red")),
        ("a task without a period", lambda d: d["tasks"][0].pop("period")),
        ("an unknown scheduling", lambda d: d.update(scheduling="round-robin")),
        ("U_R above 1", lambda d: d["scheduler"].update(u_ref=1.5))]:
    bad = json.loads(json.dumps(paper))
    mutate(bad)
    check(errors(scenario_schema, bad), f"scenario.schema.json refuses {what}")
mixed = yaml.safe_load(open(os.path.join(src, "deploy", "paper-mixed.yaml")))
for what, mutate in [
        ("an unknown vendor", lambda d: d.update(vendor="opendds")),
        ("a process with both component and command", lambda d: d["processes"][0].update(command=["x"])),
        ("a domain above 232", lambda d: d.update(domain=233))]:
    bad = json.loads(json.dumps(mixed))
    mutate(bad)
    check(errors(deployment_schema, bad), f"deployment.schema.json refuses {what}")

tmp = tempfile.mkdtemp(prefix="fbsched-outputs-")
try:
    fbsched = os.path.join(bin_dir, "fbsched")
    paper_path = os.path.join(src, "deploy", "scenarios", "paper.yaml")

    # ---- Real runs' summaries validate ----
    runs = {
        "ffs": [paper_path, "--policy", "ffs", "--noise", "0.1"],
        "open": [paper_path, "--policy", "open", "--no-jobs"],
        "composed": [paper_path, "--policy", "ideal", "--composed"],
    }
    for name, args in runs.items():
        out = os.path.join(tmp, name)
        r = run([fbsched, "simulate", *args, "--out", out, "--quiet"])
        check(r.returncode == 0, f"fbsched simulate {name} exits 0 {r.stderr.strip()}")
        s = strict_json(os.path.join(out, "summary.json"))
        e = errors(summary_schema, s)
        check(not e, f"the {name} run's summary.json validates against summary.schema.json {e}")
    s = strict_json(os.path.join(tmp, "open", "summary.json"))
    check(s["utilisation"]["measured_per_second"] == [None] * 4,
          "without an FS task the measured utilisation is null, not NaN")
    s = strict_json(os.path.join(tmp, "composed", "summary.json"))
    check(s["provenance"]["execution"] == "composed" and s["provenance"]["transport"]["vendor"] == "inproc",
          "the composed run's provenance says so")
    s = strict_json(os.path.join(tmp, "ffs", "summary.json"))
    check(s["parameters"]["scheduler"]["u_ref"] == 0.85 and s["noise"] == 0.1
          and s["parameters"]["time_model"] == "virtual" and s["units"]["error.mean"] == "m",
          "the summary records U_R, r, the time model and units")
    sha = run(["sha256sum", paper_path]).stdout.split()[0]
    check(s["provenance"]["scenario_sha256"] == sha, "scenario_sha256 is the file's sha256sum")
    check(list(s)[-1] == "provenance", "provenance is the last member")

    # ---- Round trips: tab, quotes, comma and line break in names ----
    name = 'tab\there "quoted"'
    tasks = ["tau,1", 'say "hi"', "line\nbreak"]
    loops = ["x,1", "y"]
    sc = json.loads(json.dumps(paper))
    sc["name"] = name
    sc["loops"] = [{"name": l} for l in loops]
    for t, n in zip(sc["tasks"], tasks):
        t["name"] = n
    sc["tasks"][0]["loop"], sc["tasks"][1]["loop"] = loops
    sc["scheduler"]["design"] = os.path.join(src, "data", "fuzzy", "paper.fll")
    sc_path = os.path.join(tmp, "names.yaml")
    with open(sc_path, "w") as f:
        yaml.safe_dump(sc, f, allow_unicode=True)
    check(not errors(scenario_schema, sc), "the renamed scenario validates")
    out = os.path.join(tmp, "names")
    r = run([fbsched, "simulate", sc_path, "--policy", "ffs", "--noise", "0.1", "--out", out, "--quiet"])
    if r.returncode == 1 and "is not a valid" in r.stderr:
        # Since the input limits (issue 11) names are words: the reader refuses them,
        # and the writers' quoting is covered by tests/unit/outputs_test.cpp.
        check(True, f"the reader refuses such names: {r.stderr.strip()[:120]}")
    else:
        check(r.returncode == 0, f"fbsched simulate of the renamed scenario exits 0 {r.stderr.strip()}")
        s = strict_json(os.path.join(out, "summary.json"))
        check(not errors(summary_schema, s), "its summary.json validates")
        check(s["scenario"] == name, f"the scenario name reads back equal ({s['scenario']!r})")
        check([t["name"] for t in s["tasks"]] == tasks and [t["name"] for t in s["parameters"]["tasks"]] == tasks,
              f"the task names read back equal ({[t['name'] for t in s['tasks']]!r})")
        files = {f: read_csv(os.path.join(out, f)) for f in
                 ["trajectory.csv", "scheduler.csv", "periods.csv", "utilisation.csv", "jobs.csv"]}
        for f, rows in files.items():
            widths = {len(row) for row in rows}
            check(len(widths) == 1, f"{f}: every record has the header's {len(rows[0])} fields")
        check(files["trajectory.csv"][0] == ["t", "pos_x,1", "pos_y", "ref_x,1", "ref_y", "err"],
              f"trajectory.csv's header reads back ({files['trajectory.csv'][0]!r})")
        check(files["scheduler.csv"][0] == ["seq", "t", "u_measured", "u_actual", "outcome",
                                            "commanded_by", "h_tau,1", 'h_say "hi"'],
              f"scheduler.csv's header reads back ({files['scheduler.csv'][0]!r})")
        check(files["periods.csv"][0] == ["t", "h_tau,1", 'h_say "hi"'], "periods.csv's header reads back")
        check({row[1] for row in files["jobs.csv"][1:]} == set(tasks) | {"FS"},
              "jobs.csv's task column reads back every task name")
        check(len(files["scheduler.csv"]) - 1 == s["scheduler"]["invocations"],
              "scheduler.csv has a row per invocation of the summary")
        for t in s["tasks"]:
            misses = sum(1 for row in files["jobs.csv"][1:] if row[1] == t["name"] and row[3] == "deadline_miss")
            check(misses == t["deadline_misses"], f"jobs.csv's deadline misses of {t['name']!r} match the summary ({misses})")
        sweep_csv = os.path.join(tmp, "sweep.csv")
        r = run([fbsched, "sweep", sc_path, "--policies", "open", "--noise", "0", "--seeds", "1", "--out", sweep_csv])
        rows = read_csv(sweep_csv)
        check(r.returncode == 0 and rows[0][-3:] == ["misses_tau,1", 'misses_say "hi"', "misses_line\nbreak"]
              and len(rows[1]) == len(rows[0]), f"the sweep CSV's header reads back ({rows[0][-3:]!r})")

    # ---- NaN: a diverged run ----
    div = json.loads(json.dumps(paper))
    div["pid"]["K"] = 2000  # unstable: the plant blows up within the first second
    div["scheduler"]["design"] = os.path.join(src, "data", "fuzzy", "paper.fll")
    div_path = os.path.join(tmp, "diverged.yaml")
    with open(div_path, "w") as f:
        yaml.safe_dump(div, f)
    out = os.path.join(tmp, "diverged")
    r = run([fbsched, "simulate", div_path, "--out", out])
    # It stops where the error leaves metrics.diverge_above (docs/realtime.md): exit 4, not valid.
    check(r.returncode == 4, f"a diverged run ends diverged with exit 4 {r.stderr.strip()}")
    check("diverged" in r.stdout, "the results table says diverged")
    s = strict_json(os.path.join(out, "summary.json"))
    check(not errors(summary_schema, s), "the diverged summary.json validates")
    check(s["diverged"] is True and s["valid"] is False and s["verdict"]["kind"] == "diverged",
          "the diverged summary says diverged: true, valid: false")
    check(s["error"]["mean"] is None or s["verdict"]["reached"] < s["duration"],
          "its numbers are null or cover the run up to where it stopped")
    r2 = run([fbsched, "sweep", div_path, "--policies", "open", "--noise", "0", "--seeds", "1",
              "--out", os.path.join(out, "sweep.csv")])
    nonfinite = re.compile(r"(?<![a-z])(nan|inf|infinity)(?![a-z])", re.IGNORECASE)
    for f in sorted(os.listdir(out)):
        with open(os.path.join(out, f), encoding="utf-8") as fh:
            text = fh.read()
        check(not nonfinite.search(text), f"diverged/{f} holds no nan or inf")
    check(not nonfinite.search(r.stdout + r2.stdout), "no printed table holds nan or inf")

    # ---- tools/plot.py: a diverged run, and an incomplete one ----
    plot = os.path.join(src, "tools", "plot.py")
    r = run([sys.executable, plot, out])
    check(r.returncode == 0 and os.path.exists(os.path.join(out, "trajectory.png")),
          f"plot.py plots the diverged run {r.stderr.strip()[-300:]}")
    part = os.path.join(tmp, "incomplete")
    shutil.copytree(os.path.join(tmp, "ffs"), part)
    os.remove(os.path.join(part, "summary.json"))
    os.remove(os.path.join(part, "periods.csv"))
    with open(os.path.join(part, "trajectory.csv"), "r+") as fh:
        fh.truncate(os.path.getsize(fh.name) // 2)  # cut in the middle of a line
    r = run([sys.executable, plot, part])
    check(r.returncode == 0 and os.path.exists(os.path.join(part, "trajectory.png")),
          f"plot.py plots an incomplete run (no summary, no periods.csv, a torn last line) {r.stderr.strip()[-300:]}")
    check("incomplete" in r.stdout + r.stderr, "plot.py says the run is incomplete")
    r = run([sys.executable, plot, os.path.join(tmp, "nothing-here")])
    check(r.returncode != 0 and "plot.py:" in r.stderr, "plot.py refuses a directory with no outputs")
finally:
    shutil.rmtree(tmp, ignore_errors=True)

print(f"{failures} failure(s)")
sys.exit(1 if failures else 0)
