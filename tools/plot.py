#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Plots fbsched run outputs like the paper's Figs 5-8.

usage: tools/plot.py RUN_DIR [RUN_DIR ...] [--out DIR]

For each run directory (written by `fbsched simulate` or the logger) it writes
RUN_DIR/trajectory.png (target and robot, tracking error over time),
RUN_DIR/periods.png (control-task periods) and RUN_DIR/utilisation.png.
With several runs it also writes OUT/error-comparison.png.
A diverged run (non-finite values: empty CSV fields, null in summary.json) and an
incomplete one (missing files, a torn last CSV line, "complete": false) are
plotted from what there is, with a note on stderr (docs/outputs.md).
Uses Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import csv
import json
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("plot.py: matplotlib is missing; install Debian's python3-matplotlib "
             "(scripts/install-deps.sh) and run with /usr/bin/python3")


NAN = float("nan")


def number(v):
    """A CSV field as a float: the empty field (docs/outputs.md: missing or not finite) is NaN."""
    try:
        x = float(v)
    except ValueError:
        return NAN
    return x if math.isfinite(x) else NAN


def read_csv(path, notes):
    """Columns of a run's CSV file as lists; {} if the file is missing or empty.

    A record whose field count is not the header's (a run cut short can leave a
    torn last line) is skipped and noted."""
    if not os.path.exists(path):
        notes.append(f"no {os.path.basename(path)}")
        return {}
    with open(path, newline="", encoding="utf-8", errors="replace") as f:
        rows = list(csv.reader(f))
    if not rows:
        notes.append(f"{os.path.basename(path)} is empty")
        return {}
    header, body = rows[0], rows[1:]
    good = [r for r in body if len(r) == len(header)]
    if len(good) != len(body):
        notes.append(f"{os.path.basename(path)}: {len(body) - len(good)} torn record(s) skipped")
    text = {"outcome", "commanded_by", "task", "event", "component", "scenario", "policy", "variable",
            "term"}
    return {k: [r[i] if k in text else number(r[i]) for r in good] for i, k in enumerate(header)}


def read_summary(d, notes):
    path = os.path.join(d, "summary.json")
    if not os.path.exists(path):
        notes.append("no summary.json")
        return {}
    try:
        with open(path, encoding="utf-8") as f:
            s = json.load(f)
    except ValueError as e:
        notes.append(f"summary.json is not valid JSON ({e})")
        return {}
    if not s.get("complete", True):
        notes.append("summary.json says the run is incomplete")
    return s


def label(s, d):
    if "policy" not in s:
        return os.path.basename(os.path.normpath(d))
    r = "" if s["policy"] in ("open", "ideal") or s.get("noise") is None else f", r = {s['noise']:g}"
    return f"{s['policy']}{r}"


def positive(values):
    """For log axes: values that are not finite and positive are left out (NaN)."""
    return [v if math.isfinite(v) and v > 0 else (1e-9 if v == 0 else NAN) for v in values]


def mean_text(s):
    if s.get("diverged"):
        return "diverged"
    mean = s.get("error", {}).get("mean")
    return f"mean error {mean * 1e3:.3g} mm" if isinstance(mean, (int, float)) else "mean error n/a"


def plot_run(d):
    notes = []
    s = read_summary(d, notes)
    name = label(s, d)
    tr = read_csv(os.path.join(d, "trajectory.csv"), notes)
    if tr and "t" in tr and "err" in tr:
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
        ax1.set_title(f"Target tracking, {name} ({mean_text(s)})")
        err = positive(tr["err"])
        if any(math.isfinite(e) for e in err):
            ax2.semilogy(tr["t"], err)
        ax2.set_xlabel("time [s]")
        ax2.set_ylabel("tracking error [m]")
        ax2.grid(True, which="both", alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "trajectory.png"), dpi=110)
        plt.close(fig)

    per = read_csv(os.path.join(d, "periods.csv"), notes)
    if per and per.get("t"):
        end = s.get("duration") or (max(tr["t"]) if tr.get("t") else per["t"][-1])
        fig, ax = plt.subplots(figsize=(7, 3.5))
        styles = iter([("-", 2.2), ("--", 1.4), (":", 1.4), ("-.", 1.4)] * 8)
        for k in per:
            if k.startswith("h_"):
                ls, lw = next(styles)
                # Periods hold between changes: draw them as steps.
                ax.step(per["t"] + [end], [v * 1e3 for v in per[k]] + [per[k][-1] * 1e3],
                        where="post", label=k[2:], ls=ls, lw=lw)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("period [ms]")
        ax.set_title(f"Task periods, {name}")
        ax.legend()
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "periods.png"), dpi=110)
        plt.close(fig)

    ut = read_csv(os.path.join(d, "utilisation.csv"), notes)
    sch = read_csv(os.path.join(d, "scheduler.csv"), notes)
    if ut and ut.get("t0"):
        u_ref = s.get("parameters", {}).get("scheduler", {}).get("u_ref")
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.step(ut["t0"], ut["u_actual"], where="post", label="actual (busy fraction)")
        if sch.get("t"):
            ax.plot(sch["t"], sch["u_measured"], ".", ms=3, label="measured Û")
        ax.axhline(u_ref if isinstance(u_ref, (int, float)) else 0.85, color="k", ls="--", lw=0.8, label="U_R")
        ax.set_ylim(0, 1.05)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("utilisation")
        ax.set_title(f"CPU utilisation, {name}")
        ax.legend(loc="lower right")
        fig.tight_layout()
        fig.savefig(os.path.join(d, "utilisation.png"), dpi=110)
        plt.close(fig)
    return s, tr, name, notes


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
        outputs = ("summary.json", "trajectory.csv", "periods.csv", "utilisation.csv")
        if not any(os.path.exists(os.path.join(d, f)) for f in outputs):
            sys.exit(f"plot.py: {d}: no summary.json or trace CSV (not an fbsched run directory)")
        s, tr, name, notes = plot_run(d)
        runs.append((s, tr, name))
        wrote = [f for f in ("trajectory.png", "periods.png", "utilisation.png")
                 if os.path.exists(os.path.join(d, f))]
        print(f"plot.py: wrote {d}/{', '.join(wrote) if wrote else 'nothing'}")
        if notes:
            print(f"plot.py: {d}: incomplete run: {'; '.join(notes)}", file=sys.stderr)
    if len(runs) > 1:
        out = out or os.path.dirname(os.path.abspath(dirs[0]))
        os.makedirs(out, exist_ok=True)
        fig, ax = plt.subplots(figsize=(7, 4))
        for s, tr, name in runs:
            if tr.get("t") and tr.get("err"):
                ax.semilogy(tr["t"], positive(tr["err"]), label=name, lw=1)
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
