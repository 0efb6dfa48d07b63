# SPDX-License-Identifier: Apache-2.0
"""The fbsched Python module against `fbsched simulate` (ctest python.module).

usage: module_test.py FBSCHED SOURCE_DIR PLUGIN   (PYTHONPATH holds the fbsched package)

Every number the module returns is compared with the file `fbsched simulate`
wrote for the same scenario and overrides: the CSV text must be the module's
double printed as the writer prints it (%.10g), or, if the writer prints
round-trip digits, parse back to the same double. Missing values are NaN in
the module and empty in the CSV, null in JSON.
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import fbsched

FBSCHED, SOURCE, PLUGIN = (os.path.abspath(a) for a in sys.argv[1:4])
PAPER = os.path.join(SOURCE, "deploy", "scenarios", "paper.yaml")
TRACES = ("trajectory", "scheduler", "periods", "utilisation", "jobs")


def same_number(x, text):
    if text == "":
        return isinstance(x, float) and math.isnan(x)
    if isinstance(x, (int, np.integer)):
        return int(text) == x
    return text == "%.10g" % x or float(text) == x


class AgainstTheCli(unittest.TestCase):
    def assert_csv(self, columns, path):
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        header, body = rows[0], rows[1:]
        self.assertEqual(header, list(columns), path)
        for j, name in enumerate(header):
            col = columns[name]
            self.assertEqual(len(col), len(body), f"{path}: {name}")
            if col.dtype.kind == "U":
                self.assertEqual(list(col), [r[j] for r in body], f"{path}: {name}")
                continue
            for k, r in enumerate(body):
                if not same_number(col[k].item(), r[j]):
                    self.fail(f"{path} row {k + 2} {name}: module {col[k]!r}, file {r[j]!r}")

    def assert_json(self, mine, theirs, where="summary"):
        if isinstance(mine, dict):
            for k, v in mine.items():
                self.assertIn(k, theirs, where)
                self.assert_json(v, theirs[k], f"{where}.{k}")
        elif isinstance(mine, (list, np.ndarray)):
            self.assertEqual(len(mine), len(theirs), where)
            for i, (a, b) in enumerate(zip(mine, theirs)):
                self.assert_json(a.item() if isinstance(a, np.generic) else a, b, f"{where}[{i}]")
        elif isinstance(mine, float):
            if theirs is None:
                self.assertTrue(math.isnan(mine), where)
            else:
                # The JSON text parsed: the same double, or the same %.10g digits.
                self.assertTrue(theirs == mine or float("%.10g" % mine) == theirs,
                                f"{where}: module {mine!r}, file {theirs!r}")
        else:
            self.assertEqual(mine, theirs, where)

    def assert_same_as_files(self, run, out):
        for t in TRACES:
            self.assert_csv(getattr(run, t), os.path.join(out, t + ".csv"))
        with open(os.path.join(out, "summary.json")) as f:
            self.assert_json(run.summary, json.load(f))

    def test_the_case_study_matches_fbsched_simulate(self):
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run([FBSCHED, "simulate", PAPER, "--quiet", "--out", tmp], check=True)
            run = fbsched.simulate(PAPER)
            self.assertEqual(run.summary["policy"], "ffs")
            self.assertEqual(len(run.scheduler["seq"]), 200)
            self.assertGreater(len(run.jobs["t"]), 1000)
            self.assert_same_as_files(run, tmp)

    def test_overrides_match_the_command_line_options(self):
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run([FBSCHED, "simulate", PAPER, "--policy", "ideal", "--noise", "0.1",
                            "--seed", "3", "--quiet", "--out", tmp], check=True)
            run = fbsched.simulate(PAPER, policy="ideal", noise=0.1, seed=3)
            self.assertEqual((run.summary["policy"], run.summary["seed"]), ("ideal", 3))
            self.assert_same_as_files(run, tmp)

    def test_a_policy_plugin_matches_and_drives_the_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(PAPER) as f:
                text = f.read().replace("  policy: ffs", "  policy: {plugin: %s}" % PLUGIN, 1)
            scenario = os.path.join(tmp, "plugin.yaml")
            with open(scenario, "w") as f:
                f.write(text.replace("../../data/", os.path.join(SOURCE, "data") + "/"))
            out = os.path.join(tmp, "out")
            subprocess.run([FBSCHED, "simulate", scenario, "--quiet", "--out", out], check=True)
            run = fbsched.simulate(PAPER, policy_plugin=PLUGIN)
            self.assertEqual(run.summary["policy"], "load-ratio")
            self.assert_same_as_files(run, out)
            # Every decision is the plug-in's law, exactly.
            h = [0.003, 0.004]
            s = run.scheduler
            for k in range(len(s["seq"])):
                eta = min(max(s["u_measured"][k] / 0.85, 0.5), 1.5)
                h = [min(0.007, eta * p) for p in h]
                self.assertEqual([s["h_tau1"][k], s["h_tau2"][k]], h, f"invocation {k}")
            self.assertIn("load-ratio", fbsched.policies(PLUGIN))


class InProcess(unittest.TestCase):
    def test_yaml_text_runs_as_the_file_does(self):
        with open(PAPER) as f:
            text = f.read()
        a = fbsched.simulate(PAPER, duration=1.0, log_jobs=False)
        b = fbsched.simulate(yaml=text, base_dir=os.path.dirname(PAPER), duration=1.0,
                             log_jobs=False)
        for t in TRACES:
            for k in getattr(a, t):
                np.testing.assert_array_equal(getattr(a, t)[k], getattr(b, t)[k], f"{t}.{k}")
        self.assertEqual(len(a.jobs["t"]), 0)

    def test_a_sweep_cell_equals_the_runs_one_by_one(self):
        rows = fbsched.sweep(PAPER, policies=["open", "ffs"], noise=[0.0, 0.1], seeds=2,
                             duration=1.0, jobs=2)
        self.assertEqual([(r["policy"], r["noise"]) for r in rows],
                         [("open", 0.0), ("ffs", 0.0), ("ffs", 0.1)])
        for r in rows:
            self.assertEqual(list(r["seeds"]), [1, 2])
            for i, seed in enumerate(r["seeds"]):
                alone = fbsched.simulate(PAPER, policy=r["policy"], noise=r["noise"],
                                         seed=int(seed), duration=1.0, log_jobs=False)
                self.assertEqual(r["mean_error"][i], alone.summary["error"]["mean"])
                np.testing.assert_array_equal(r["summaries"][i]["error"]["per_second"],
                                              alone.summary["error"]["per_second"])

    def test_the_notebook_session_of_the_docs_runs(self):
        # docs/python.md's python block, as written, from the source root.
        with open(os.path.join(SOURCE, "docs", "python.md")) as f:
            text = f.read()
        block = text.split("```python\n", 1)[1].split("```", 1)[0]
        os.environ.setdefault("MPLBACKEND", "Agg")
        cwd = os.getcwd()
        os.chdir(SOURCE)
        try:
            scope = {}
            exec(compile(block, "docs/python.md", "exec"), scope)
        finally:
            os.chdir(cwd)
        self.assertEqual(scope["run"].summary["policy"], "ffs")
        self.assertEqual(scope["ideal"].summary["seed"], 3)
        self.assertEqual(len(scope["lower"].jobs["t"]), 0)

    def test_bad_input_raises_naming_the_problem(self):
        with self.assertRaises(fbsched.ConfigError) as e:
            fbsched.simulate(yaml="name: x\nduration: -1\n", name="bad.yaml")
        self.assertIn("bad.yaml:2", str(e.exception))
        with self.assertRaises(fbsched.PolicyError) as e:
            fbsched.simulate(PAPER, policy="nope")
        self.assertIn("unknown policy 'nope'", str(e.exception))
        with self.assertRaises(fbsched.PluginError) as e:
            fbsched.simulate(PAPER, policy_plugin="/nonexistent/lib.so")
        self.assertEqual(str(e.exception), "/nonexistent/lib.so: no such policy plug-in file")
        with self.assertRaises(ValueError):
            fbsched.simulate(PAPER, noise=2.0)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
