#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Plots and tabulates scripts/remote-study.sh's runs (issue 12, point 5; docs/multi-host.md).

usage: tools/remote_study.py RUNS_CSV IMG_DIR

Writes IMG_DIR/remote-delay.png (mean tracking error against the one-way executor <-> scheduler
delay, no loss) and IMG_DIR/remote-loss.png (against the loss, no delay): per policy the median
over seeds, with the range of the seeds as a band. A run with no finite error, diverged (stopped at the
bound) or failed, is never drawn as a number: it is marked at the top of the axes and counted in the
table. Prints a Markdown table of the medians, each cell with how many of its runs were
degraded or worse.
"""
import csv
import math
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            e = r["mean_error_mm"]
            r["err"] = float(e) if e not in ("", None) else math.inf
            # A run stopped as diverged covers only the part it reached: no figure (as in sweeps).
            if not math.isfinite(r["err"]) or r["verdict"] in ("diverged", "failed"):
                r["err"] = math.inf
            r["delay"], r["loss"] = float(r["delay_ms"]), float(r["loss"])
            rows.append(r)
    return rows


def cells(rows, axis):
    """{policy: {x: [runs]}} for the delay sweep (loss 0) or the loss sweep (delay 0)."""
    out = {}
    for r in rows:
        other = r["loss"] if axis == "delay" else r["delay"]
        if other != 0:
            continue
        out.setdefault(r["policy"], {}).setdefault(r[axis], []).append(r)
    return out


def plot(data, axis, path):
    fig, ax = plt.subplots(figsize=(7, 4))
    top = max([r["err"] for p in data.values() for runs in p.values() for r in runs
               if math.isfinite(r["err"])] + [1e-3])
    for policy, by_x in sorted(data.items()):
        xs = sorted(by_x)
        med, lo, hi, bad = [], [], [], []
        for x in xs:
            errs = [r["err"] for r in by_x[x]]
            finite = [e for e in errs if math.isfinite(e)]
            med.append(statistics.median(errs) if finite and len(finite) * 2 > len(errs) else math.nan)
            lo.append(min(finite) if finite else math.nan)
            hi.append(max(finite) if finite else math.nan)
            if len(finite) < len(errs):
                bad.append(x)
        (line,) = ax.plot(xs, med, marker="o", label=policy)
        ax.fill_between(xs, lo, hi, alpha=0.15, color=line.get_color())
        if bad:
            ax.plot(bad, [top * 1.5] * len(bad), marker="x", linestyle="none", color=line.get_color())
    ax.set_yscale("log")
    xs_all = sorted({x for p in data.values() for x in p})
    if axis == "delay":
        ax.set_xscale("symlog", linthresh=0.5)
        ax.set_xlim(left=0, right=max(xs_all) * 1.1)
        ax.set_xticks(xs_all, [f"{x:g}" for x in xs_all])
        ax.set_xlabel("one-way delay executor <-> scheduler [ms] (T_FS = 20 ms)")
    else:
        ax.set_xlabel("packet loss executor <-> scheduler (each direction)")
    ax.set_ylabel("mean tracking error [mm]")
    ax.set_title("real time across hosts: median over seeds (x: diverged or failed)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def table(data, axis):
    policies = sorted(data)
    xs = sorted({x for p in data.values() for x in p})
    unit = " ms" if axis == "delay" else ""
    lines = [f"| {axis} | " + " | ".join(policies) + " |", "|---" * (len(policies) + 1) + "|"]
    for x in xs:
        row = [f"{x:g}{unit}"]
        for p in policies:
            runs = data[p].get(x, [])
            if not runs:
                row.append("–")
                continue
            errs = [r["err"] for r in runs]
            worse = sum(1 for r in runs if r["verdict"] != "valid")
            finite = [e for e in errs if math.isfinite(e)]
            m = statistics.median(errs) if finite and len(finite) * 2 > len(errs) else math.inf
            text = f"{m:.3f} mm" if math.isfinite(m) else "no finite error"
            row.append(text + (f" ({worse}/{len(runs)} not valid)" if worse else ""))
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rows = load(sys.argv[1])
    if not rows:
        sys.exit(f"remote_study.py: {sys.argv[1]} has no runs")
    for axis in ("delay", "loss"):
        data = cells(rows, axis)
        plot(data, axis, f"{sys.argv[2]}/remote-{axis}.png")
        print(f"\nMedian mean tracking error over seeds, against the {axis}:\n")
        print(table(data, axis))


if __name__ == "__main__":
    main()
