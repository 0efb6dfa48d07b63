#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Plots fbsched run outputs like the paper's Figs 5-8.

usage: tools/plot.py RUN_DIR [RUN_DIR ...] [--out DIR]

For each run directory (written by `fbsched simulate` or the logger) it writes
RUN_DIR/trajectory.png (target and robot, tracking error over time),
RUN_DIR/periods.png (control-task periods) and RUN_DIR/utilisation.png.
With several runs it also writes OUT/error-comparison.png.
Uses Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import csv
import json
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("plot.py: matplotlib is missing; install Debian's python3-matplotlib "
             "(scripts/install-deps.sh) and run with /usr/bin/python3")


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    cols = {k: [] for k in rows[0]}
    for r in rows:
        for k, v in r.items():
            try:
                cols[k].append(float(v) if v != "" else float("nan"))
            except ValueError:
                cols[k].append(v)
    return cols


def label(summary):
    r = "" if summary["policy"] in ("open", "ideal") else f", r = {summary['noise']:g}"
    return f"{summary['policy']}{r}"


def plot_run(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    tr = read_csv(os.path.join(d, "trajectory.csv"))
    loops = [k[4:] for k in tr if k.startswith("pos_")]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 7), gridspec_kw={"height_ratios": [3, 2]})
    if len(loops) >= 2:
        a, b = loops[0], loops[1]
        ax1.plot(tr["ref_" + a], tr["ref_" + b], "k-", lw=1.5, label="target")
        step = max(1, len(tr["t"]) // 80)
        xs = tr["pos_" + a][::step]
        ys = tr["pos_" + b][::step]
        inside = [(x, y) for x, y in zip(xs, ys) if -0.5 <= x <= 2.5 and -0.5 <= y <= 1.5]
        if inside:
            ax1.plot([p[0] for p in inside], [p[1] for p in inside], "o", mfc="none", ms=5, label="robot")
        ax1.set_xlim(-0.2, 2.2)
        ax1.set_ylim(-0.2, 1.2)
        ax1.set_aspect("equal")
        ax1.set_xlabel(f"{a} [m]")
        ax1.set_ylabel(f"{b} [m]")
        ax1.legend(loc="lower center")
    ax1.set_title(f"Target tracking, {label(s)} (mean error {s['error']['mean'] * 1e3:.3g} mm)")
    ax2.semilogy(tr["t"], [max(e, 1e-9) for e in tr["err"]])
    ax2.set_xlabel("time [s]")
    ax2.set_ylabel("tracking error [m]")
    ax2.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "trajectory.png"), dpi=110)
    plt.close(fig)

    per = read_csv(os.path.join(d, "periods.csv"))
    fig, ax = plt.subplots(figsize=(7, 3.5))
    styles = iter([("-", 2.2), ("--", 1.4), (":", 1.4), ("-.", 1.4)] * 8)
    for k in per:
        if k.startswith("h_"):
            ls, lw = next(styles)
            # Periods hold between changes: draw them as steps.
            ax.step(per["t"] + [s["duration"]], [v * 1e3 for v in per[k]] + [per[k][-1] * 1e3],
                    where="post", label=k[2:], ls=ls, lw=lw)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("period [ms]")
    ax.set_title(f"Task periods, {label(s)}")
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "periods.png"), dpi=110)
    plt.close(fig)

    ut = read_csv(os.path.join(d, "utilisation.csv"))
    sch = read_csv(os.path.join(d, "scheduler.csv")) if os.path.getsize(os.path.join(d, "scheduler.csv")) > 60 else {}
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.step(ut["t0"], ut["u_actual"], where="post", label="actual (busy fraction)")
    if sch:
        ax.plot(sch["t"], sch["u_measured"], ".", ms=3, label="measured Û")
    ax.axhline(0.85, color="k", ls="--", lw=0.8, label="U_R")
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("utilisation")
    ax.set_title(f"CPU utilisation, {label(s)}")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "utilisation.png"), dpi=110)
    plt.close(fig)
    return s, tr


def main(argv):
    out = None
    dirs = []
    i = 0
    while i < len(argv):
        if argv[i] == "--out":
            out = argv[i + 1]
            i += 2
        else:
            dirs.append(argv[i])
            i += 1
    if not dirs:
        sys.exit(__doc__)
    runs = []
    for d in dirs:
        if not os.path.exists(os.path.join(d, "summary.json")):
            sys.exit(f"plot.py: {d}: no summary.json (not an fbsched run directory)")
        runs.append(plot_run(d))
        print(f"plot.py: wrote {d}/trajectory.png, periods.png, utilisation.png")
    if len(runs) > 1:
        out = out or os.path.dirname(os.path.abspath(dirs[0]))
        os.makedirs(out, exist_ok=True)
        fig, ax = plt.subplots(figsize=(7, 4))
        for s, tr in runs:
            ax.semilogy(tr["t"], [max(e, 1e-9) for e in tr["err"]], label=label(s), lw=1)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("tracking error [m]")
        ax.set_title("Tracking error by policy")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, "error-comparison.png"), dpi=110)
        plt.close(fig)
        print(f"plot.py: wrote {out}/error-comparison.png")


if __name__ == "__main__":
    main(sys.argv[1:])
