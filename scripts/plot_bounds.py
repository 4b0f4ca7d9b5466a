#!/usr/bin/env python3
"""Figures of a study over variants (Study/Vary), drawn into its directory.

    python3 scripts/plot_bounds.py STUDY_DIR

bounds.png          s_ductile (delta_50 / delta_c falls to 1.4) and s_brittle
                    (it reaches 1, within the tolerance 0.05) of each variant,
                    with +-1 standard deviation over the seeds' own bounds,
                    and the paper's bounds 0.7 and 1.5.
fig10_variants.png  every variant's delta_50 / delta_c (ratio of the means)
                    against s on one Fig. 10, with the class bounds and the s
                    of the paper's experiments (Tables 1, 2 and 4).

Reads STUDY_DIR/bounds.csv and each variant's STUDY_DIR/<variant>/study.csv
(the variant's directory name as ldemfem makes it). draw_bounds() and
draw_variants() serve other scripts too (examples/grip-influence/bounds.py).
Exit status 3 if matplotlib is missing, 1 with one line on standard error
otherwise.
"""

import csv
import math
import os
import re
import sys
import warnings

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_study import fig10_axes  # noqa: E402

warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN bounds: nothing to draw


def variant_directory(value):
    """The directory ldemfem gives a variant (study.cc variant_directory())."""
    name = "_".join(part for part in re.split(r"[^A-Za-z0-9.+-]+", value) if part)
    return name or "_"


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def read_variants(directory, labels=None):
    """[(label, bounds.csv row, study.csv rows)] of the study in directory."""
    labels = labels or {}
    return [(labels.get(row["variant"], row["variant"]), row,
             read_csv(os.path.join(directory, variant_directory(row["variant"]), "study.csv")))
            for row in read_csv(os.path.join(directory, "bounds.csv"))]


def draw_bounds(ax, variants):
    """The two bounds of each variant, +-1 sd over the seeds, with the
    paper's 0.7 and 1.5."""
    for i, (_, row, _) in enumerate(variants):
        for key, colour, name in (("s_ductile", "tab:red", r"$s$ where $\delta_{50}/\delta_c$ = 1.4"),
                                  ("s_brittle", "tab:blue", r"$s$ where it reaches 1.05")):
            v, sd = float(row[key]), float(row[key + "_sd"])
            ax.errorbar([i], [v], yerr=[0 if math.isnan(sd) else sd], fmt="o", color=colour,
                        capsize=4, label=name if i == 0 else None)
    for level, text in ((0.7, "paper: brittle below 0.7"), (1.5, "paper: ductile above 1.5")):
        ax.axhline(level, color="grey", ls=":", lw=0.8)
        ax.text(len(variants) - 0.5, level, text, fontsize=7, ha="right", va="bottom", color="grey")
    ax.set_xticks(range(len(variants)))
    ax.set_xticklabels([v[0] for v in variants], rotation=15, fontsize=7)
    ax.set_xlim(-0.5, len(variants) - 0.5)
    ax.set_ylabel("s")
    ax.set_title("Bounds of s by the curve, per variant (+-1 sd over the seeds)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def draw_variants(ax, variants):
    """Every variant's Fig. 10 on one axis, with the class bounds and the s
    of the paper's experiments."""
    for label, _, study in variants:
        if study:
            ax.plot([float(r["s"]) for r in study],
                    [float(r["delta_50_mean"]) / float(r["delta_c_mean"]) for r in study],
                    "o-", ms=4, label=label)
    fig10_axes(ax, r"$\delta_{50}/\delta_c$ against s, per variant")


def main():
    if len(sys.argv) != 2:
        print("usage: plot_bounds.py STUDY_DIR", file=sys.stderr)
        return 1
    directory = sys.argv[1]
    variants = read_variants(directory)
    for name, draw in (("bounds.png", draw_bounds), ("fig10_variants.png", draw_variants)):
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        draw(ax, variants)
        fig.tight_layout()
        fig.savefig(os.path.join(directory, name), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as error:  # one line, not a traceback
        print(f"plot_bounds.py: {type(error).__name__}: {error}", file=sys.stderr)
        sys.exit(1)
