#!/usr/bin/env python3
"""Figures of a study over variants (Study/Vary), drawn into its directory.

    python3 scripts/plot_bounds.py STUDY_DIR

bounds.png        s_ductile (delta_50 / delta_c falls to 1.4) and s_brittle
                  (it reaches 1, within the tolerance 0.05) of each variant,
                  with +-1 standard deviation over the seeds' own bounds, and
                  the paper's bounds 0.7 and 1.5.
fig10_variants.png  every variant's delta_50 / delta_c (ratio of the means)
                  against s on one Fig. 10, with the class bounds and the s
                  of the paper's experiments (Tables 1, 2 and 4).

Reads STUDY_DIR/bounds.csv and each variant's STUDY_DIR/<variant>/study.csv
(the variant's directory name as ldemfem makes it). Exit status 3 if
matplotlib or numpy is missing, 1 with one line on standard error otherwise.
"""

import csv
import warnings
import math
import os
import re
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_tables  # noqa: E402
from plot_study import experiments_rug  # noqa: E402

warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN bounds: nothing to draw


def variant_directory(value):
    """The directory ldemfem gives a variant (study.cc variant_directory())."""
    name = "_".join(part for part in re.split(r"[^A-Za-z0-9.+-]+", value) if part)
    return name or "_"


def main():
    if len(sys.argv) != 2:
        print("usage: plot_bounds.py STUDY_DIR", file=sys.stderr)
        return 1
    directory = sys.argv[1]
    with open(os.path.join(directory, "bounds.csv")) as f:
        rows = list(csv.DictReader(f))
    names = [r["variant"] for r in rows]
    x = range(len(rows))

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for key, colour, label in (("s_ductile", "tab:red", r"$s_{ductile}$: $\delta_{50}/\delta_c$ = 1.4"),
                               ("s_brittle", "tab:blue", r"$s_{brittle}$: $\delta_{50}/\delta_c$ = 1.05")):
        y = [float(r[key]) for r in rows]
        sd = [float(r[key + "_sd"]) for r in rows]
        ax.errorbar(x, y, yerr=[0 if math.isnan(v) else v for v in sd], fmt="o", color=colour,
                    capsize=4, label=label)
    for level in (0.7, 1.5):
        ax.axhline(level, color="grey", ls=":", lw=0.8)
    ax.text(len(rows) - 0.5, 0.7, "paper: brittle below 0.7", fontsize=7, ha="right", va="bottom", color="grey")
    ax.text(len(rows) - 0.5, 1.5, "paper: ductile above 1.5", fontsize=7, ha="right", va="bottom", color="grey")
    ax.set_xticks(list(x))
    ax.set_xticklabels(names, rotation=20, fontsize=8)
    ax.set_xlim(-0.5, len(rows) - 0.5)
    ax.set_ylabel("s")
    ax.set_title("Bounds of s by the curve, per variant (+-1 sd over seeds)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "bounds.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for name in names:
        path = os.path.join(directory, variant_directory(name), "study.csv")
        with open(path) as f:
            study = list(csv.DictReader(f))
        if not study:
            continue
        s = [float(r["s"]) for r in study]
        ratio = [float(r["delta_50_mean"]) / float(r["delta_c_mean"]) for r in study]
        ax.plot(s, ratio, "o-", ms=4, label=name)
    for y in (1.0, 1.4):
        ax.axhline(y, color="grey", ls="--", lw=0.8)
    for xv in (0.7, 1.5):
        ax.axvline(xv, color="grey", ls=":", lw=0.8)
    experiments_rug(ax)
    ax.set_xscale("log")
    ax.set_xlabel("brittleness number s (from the mean $\\sigma_p$)")
    ax.set_ylabel(r"$\delta_{50} / \delta_c$")
    ax.set_title(r"$\delta_{50}/\delta_c$ against s, per variant", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "fig10_variants.png"), dpi=120)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as error:  # one line, not a traceback
        print(f"plot_bounds.py: {type(error).__name__}: {error}", file=sys.stderr)
        sys.exit(1)
