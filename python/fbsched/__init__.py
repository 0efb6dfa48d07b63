# SPDX-License-Identifier: Apache-2.0
"""fbsched in Python: run the case study in process and get its traces as numpy arrays.

    import fbsched
    run = fbsched.simulate("paper.yaml", policy="ideal", noise=0.1, seed=3)
    run.trajectory["err"].mean(), run.summary["error"]["mean"]
    rows = fbsched.sweep("paper.yaml", policies=["ffs", "ideal"], noise=[0, 0.1], seeds=10)

The numbers are those `fbsched simulate` writes for the same scenario and
overrides (bit for bit: the same C++ runs). See docs/python.md.
"""
import os

from ._fbsched import ConfigError, PluginError, PolicyError, __version__, git_commit
from . import _fbsched

__all__ = ["Run", "simulate", "sweep", "policies", "ConfigError", "PolicyError", "PluginError",
           "__version__", "git_commit"]


def _source(scenario, yaml, name, base_dir):
    if (scenario is None) == (yaml is None):
        raise ValueError("give exactly one of a scenario file or yaml=TEXT")
    if scenario is not None:
        return {"file": os.fspath(scenario)}
    return {"yaml": yaml, "name": name,
            "base_dir": os.fspath(base_dir) if base_dir is not None else os.getcwd()}


def _plugin(policy_plugin):
    return os.fspath(policy_plugin) if policy_plugin is not None else None


class Run:
    """One run's traces and summary.

    Each trace is a dict of numpy arrays, one per column of the CSV file of the
    same name that `fbsched simulate` writes (docs/outputs.md), in the same units
    (seconds, metres, utilisation as a fraction); NaN where the CSV has no value:

    - trajectory: t, pos_<loop>, ref_<loop>, err (the tracking-error grid)
    - scheduler: seq, t, u_measured, u_actual, outcome, commanded_by, h_<task> (one row per FS
      invocation)
    - periods: t, h_<task> (each period change, from the nominal periods at t = 0)
    - utilisation: t0, t1, u_actual (busy fraction per window)
    - jobs: t, task, job, event (the job log; empty with log_jobs=False)

    summary is summary.json's figures as a dict, with full-precision floats,
    numpy arrays for the per-second lists, and NaN for null.
    """

    __slots__ = ("trajectory", "scheduler", "periods", "utilisation", "jobs", "summary", "loops",
                 "tasks", "control_tasks")

    def __init__(self, d):
        for k in self.__slots__:
            setattr(self, k, d[k])

    def __repr__(self):
        s = self.summary
        return (f"<fbsched.Run {s['scenario']} policy {s['policy']} noise {s['noise']} "
                f"seed {s['seed']}: mean error {s['error']['mean']:.6g} m>")


def simulate(scenario=None, *, yaml=None, name="<yaml>", base_dir=None, policy=None, noise=None,
             seed=None, duration=None, policy_plugin=None, log_jobs=True):
    """Runs a scenario in process, as `fbsched simulate` does, and returns a Run.

    scenario: a scenario file; or yaml: the scenario as text (relative paths in it
    resolve against base_dir, default the working directory; name stands for the
    file in error messages). policy, noise (r), seed and duration override the
    scenario's, as the command-line options do; policy_plugin loads a policy
    plug-in (docs/plugins.md) whose policy is used unless policy names another.
    Raises ConfigError (a ValueError naming file, line and key), PolicyError or
    PluginError.
    """
    return Run(_fbsched.simulate(**_source(scenario, yaml, name, base_dir), policy=policy,
                                 noise=noise, seed=seed, duration=duration,
                                 policy_plugin=_plugin(policy_plugin), log_jobs=log_jobs))


def sweep(scenario=None, *, yaml=None, name="<yaml>", base_dir=None, policies=None, noise=None,
          seeds=None, seed=None, duration=None, policy_plugin=None, jobs=None):
    """Runs every policy at every noise level over consecutive seeds, as `fbsched sweep` does.

    policies, noise and seeds default to the scenario's sweep block; seeds are
    seed, seed + 1, ... (seed: the scenario's unless given). open and ideal do not
    read the measurement, so they run at noise 0 only. A plug-in's policy joins
    the policies unless they are given. jobs: worker threads (default: up to 2).
    Returns one dict per cell, in order: policy, noise, seeds, mean_error and
    max_error (numpy arrays, one entry per seed) and summaries (one dict per seed).
    The numbers do not depend on jobs.
    """
    if jobs is None:
        jobs = max(1, min(2, os.cpu_count() or 1))
    return _fbsched.sweep(**_source(scenario, yaml, name, base_dir),
                          policies=list(policies) if policies is not None else None,
                          noise=[float(r) for r in noise] if noise is not None else None,
                          seeds=seeds, seed=seed, duration=duration,
                          policy_plugin=_plugin(policy_plugin), jobs=jobs)


def policies(policy_plugin=None):
    """The policies this build knows, with a plug-in's if one is given."""
    return _fbsched.policies(_plugin(policy_plugin))
