#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Reproduces the membership-function search of docs/fuzzy.md.

Usage: tests/fuzzy/tools/variant_search.py PATH/TO/fbsched-fuzzy-table

Writes each variant of the paper design as FLL, evaluates it with the real
generator (--csv gives the raw centroids), re-rounds the raw centroids by each
rounding rule, and prints the Table 2 match count as a markdown table.
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

IN = ["NB", "NS", "ZE", "PS", "PB"]
OUT = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"]
TABLE1 = {"NB": "PB PB PB PB PM", "NS": "PB PB PM PS ZE", "ZE": "PM PS ZE ZE NS",
          "PS": "PS ZE ZE NS NM", "PB": "ZE NS NM NB NB"}


def tri(a, b, c):
    return f"Triangle {a:.15g} {b:.15g} {c:.15g}"


def fll(in_w, in_shoulder, out_peaks, out_w, out_shoulder, defuzz, res):
    s = "Engine: variant\n"
    for v in ("E", "EC"):
        s += f"InputVariable: {v}\n  enabled: true\n  range: -6 6\n  lock-range: true\n"
        for k, n in enumerate(IN):
            c = 3 * (k - 2)
            if in_shoulder and k in (0, 4):
                s += f"  term: {n} Ramp {c + in_w if k == 0 else c - in_w:.15g} {c}\n"
            else:
                s += f"  term: {n} {tri(c - in_w, c, c + in_w)}\n"
    s += ("OutputVariable: RF\n  enabled: true\n  range: -7 7\n  lock-range: false\n"
          f"  aggregation: Maximum\n  defuzzifier: {defuzz} {res}\n  default: nan\n"
          "  lock-previous: false\n")
    for k, (n, c) in enumerate(zip(OUT, out_peaks)):
        if out_shoulder and k == 0:
            s += f"  term: {n} Trapezoid -8 -8 {c:.15g} {c + out_w:.15g}\n"
        elif out_shoulder and k == 6:
            s += f"  term: {n} Trapezoid {c - out_w:.15g} {c:.15g} 8 8\n"
        else:
            s += f"  term: {n} {tri(c - out_w, c, c + out_w)}\n"
    s += ("RuleBlock: rules\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n"
          "  implication: Minimum\n  activation: General\n")
    for e in IN:
        for ec, rf in zip(IN, TABLE1[e].split()):
            s += f"  rule: if E is {e} and EC is {ec} then RF is {rf}\n"
    return s


def snap(x, tol=1e-3):
    tie = math.floor(x) + 0.5
    return tie if abs(x - tie) < tol else x


ROUNDING = {
    "half up, snapped (chosen)": lambda x: math.floor(snap(x) + 0.5),
    "half up, unsnapped": lambda x: math.floor(x + 0.5),
    "half away from zero, snapped": lambda x: int(math.copysign(math.floor(abs(snap(x)) + 0.5), x)),
    "half to even, snapped": lambda x: round(snap(x)),
    "toward zero": math.trunc,
    "floor": math.floor,
}


def evaluate(tool, text, tmp):
    path = os.path.join(tmp, "variant.fll")
    with open(path, "w") as f:
        f.write(text)
    subprocess.run([tool, path, "--csv", tmp], check=True, capture_output=True)
    with open(os.path.join(tmp, "fuzzy-table.csv")) as f:
        return [(float(r["raw"]), int(r["reference"])) for r in csv.DictReader(f)]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    tool = sys.argv[1]
    s = 7 / 3
    even = [s * k for k in range(-3, 4)]
    twos = [2 * k for k in range(-3, 4)]
    variants = [
        ("outputs every 7/3 (peaks +-7), width 7/3", dict(out_peaks=even, out_w=s)),
        ("outputs every 7/3, width 2", dict(out_peaks=even, out_w=2)),
        ("outputs every 7/3, width 3", dict(out_peaks=even, out_w=3)),
        ("outputs every 2 (peaks +-6), width 2", dict(out_peaks=twos, out_w=2)),
        ("outputs every 2, NB/PB shoulders to +-7", dict(out_peaks=twos, out_w=2, out_shoulder=True)),
        ("outputs 0,+-2.5,+-5,+-7, width 7/3", dict(out_peaks=[-7, -5, -2.5, 0, 2.5, 5, 7], out_w=s)),
        ("inputs width 4 (more overlap)", dict(out_peaks=even, out_w=s, in_w=4)),
        ("inputs NB/PB as shoulders", dict(out_peaks=even, out_w=s, in_shoulder=True)),
        ("centroid resolution 100", dict(out_peaks=even, out_w=s, res=100)),
        ("centroid resolution 10000", dict(out_peaks=even, out_w=s, res=10000)),
        ("bisector instead of centroid", dict(out_peaks=even, out_w=s, defuzz="Bisector")),
        ("mean of maximum instead of centroid", dict(out_peaks=even, out_w=s, defuzz="MeanOfMaximum")),
    ]
    names = list(ROUNDING)
    print("| variant | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    with tempfile.TemporaryDirectory() as tmp:
        for label, kw in variants:
            args = dict(in_w=3, in_shoulder=False, out_shoulder=False, defuzz="Centroid", res=1000)
            args.update(kw)
            cells = evaluate(tool, fll(**args), tmp)
            row = []
            for name in names:
                diffs = [ROUNDING[name](raw) - ref for raw, ref in cells]
                matches = sum(d == 0 for d in diffs)
                worst = max(abs(d) for d in diffs)
                row.append(f"{matches}" + ("" if worst <= 1 else f" (max off {worst})"))
            print(f"| {label} | " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
