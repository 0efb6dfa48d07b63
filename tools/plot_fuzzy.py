#!/usr/bin/env /usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Plots the fuzzy design: membership functions and the look-up table surface.

Usage:
    fbsched fuzzy-table DESIGN --csv CSV_DIR      # or build/.../fbsched-fuzzy-table
    tools/plot_fuzzy.py CSV_DIR OUT_DIR

Reads CSV_DIR/fuzzy-mf.csv and CSV_DIR/fuzzy-table.csv and writes
OUT_DIR/fuzzy-mf.png, fuzzy-surface.png and fuzzy-table.png.
"""
import csv
import os
import sys
from collections import defaultdict

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # the pyenv python3 on PATH may lack Debian's modules
    sys.exit(f"plot_fuzzy.py: {e}. Install python3-matplotlib and python3-numpy "
             f"and run with /usr/bin/python3 (this is {sys.executable}).")


def read_rows(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"plot_fuzzy.py: {e}; create it with 'fbsched fuzzy-table DESIGN --csv DIR'")


def plot_mf(rows, out):
    curves = defaultdict(lambda: defaultdict(lambda: ([], [])))
    order = []
    for r in rows:
        if r["variable"] not in order:
            order.append(r["variable"])
        xs, ys = curves[r["variable"]][r["term"]]
        xs.append(float(r["x"]))
        ys.append(float(r["membership"]))
    fig, axes = plt.subplots(len(order), 1, figsize=(7, 2.2 * len(order)), dpi=75)
    for ax, var in zip(np.atleast_1d(axes), order):
        for term, (xs, ys) in curves[var].items():
            ax.plot(xs, ys, label=term)
            peak = xs[int(np.argmax(ys))]
            ax.annotate(term, (peak, 1.02), ha="center", fontsize=8)
        ax.set_ylim(0, 1.15)
        ax.set_xlim(min(xs), max(xs))
        ax.set_ylabel(var)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[-1].set_xlabel("quantised universe")
    fig.suptitle("Membership functions (reconstruction of the paper's Figure 4)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fuzzy-mf.png"))
    plt.close(fig)


def grids(rows):
    n = 13
    raw, gen, ref = (np.zeros((n, n)) for _ in range(3))
    for r in rows:
        i, j = int(r["e"]) + 6, int(r["ec"]) + 6
        raw[i, j], gen[i, j], ref[i, j] = float(r["raw"]), int(r["generated"]), int(r["reference"])
    return raw, gen, ref


def plot_surface(raw, ref, out):
    q = np.arange(-6, 7)
    ec, e = np.meshgrid(q, q)
    fig = plt.figure(figsize=(7, 5.5), dpi=75)
    ax = fig.add_subplot(projection="3d")
    ax.plot_surface(ec, e, raw, cmap="coolwarm", alpha=0.8, linewidth=0)
    ax.scatter(ec.ravel(), e.ravel(), ref.ravel(), color="k", s=6, label="paper Table 2")
    ax.set_xlabel("ec (quantised)")
    ax.set_ylabel("e (quantised)")
    ax.set_zlabel("RF  (eta = 1 + RF/14)")
    ax.set_title("Raw centroid of the design, with the paper's Table 2")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fuzzy-surface.png"))
    plt.close(fig)


def plot_table(gen, ref, out):
    fig, ax = plt.subplots(figsize=(6.5, 5.5), dpi=75)
    im = ax.imshow(gen, cmap="coolwarm", vmin=-7, vmax=7, origin="upper",
                   extent=(-6.5, 6.5, 6.5, -6.5))
    for i in range(13):
        for j in range(13):
            differs = gen[i, j] != ref[i, j]
            ax.text(j - 6, i - 6, f"{int(gen[i, j])}" + (f"\n({int(ref[i, j])})" if differs else ""),
                    ha="center", va="center", fontsize=7,
                    fontweight="bold" if differs else "normal")
    ax.set_xticks(range(-6, 7))
    ax.set_yticks(range(-6, 7))
    ax.set_xlabel("ec (quantised)")
    ax.set_ylabel("e (quantised)")
    n = int((gen == ref).sum())
    ax.set_title(f"Generated table, {n}/169 match Table 2 (bold: differs, paper value below)", fontsize=9)
    fig.colorbar(im, ax=ax, label="RF")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fuzzy-table.png"))
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    plot_mf(read_rows(os.path.join(src, "fuzzy-mf.csv")), out)
    raw, gen, ref = grids(read_rows(os.path.join(src, "fuzzy-table.csv")))
    plot_surface(raw, ref, out)
    plot_table(gen, ref, out)
    print(f"wrote {out}/fuzzy-mf.png, fuzzy-surface.png, fuzzy-table.png")


if __name__ == "__main__":
    main()
