#!/usr/bin/env python3
"""Figures of an ldemfem study (subsection Study), drawn into its directory.

    python3 scripts/plot_study.py STUDY_DIR

fig7_curves.png        stress-displacement curves of every run, coloured by
                       size, with linear and logarithmic displacement axes
                       (Fig. 7 of the paper).
fig9_size_effect.png   mean peak stress, and mean delta_c and delta_u, against
                       the size b with bars of +-2 standard deviations
                       (standard deviation = CV x mean), log axes (Fig. 9).
fig10_ductility.png    delta_50 / delta_c (ratio of the means) against the
                       brittleness number s, with the class bounds (Fig. 10).

Where the study is the paper's granite series (its sizes are in Table 7 of
data/paper/table7_ldem_granite.csv), the paper's values are drawn on each
figure in grey: the peaks (delta_c, sigma_p) and delta_u of Table 7 on Fig. 7,
its means +-2 standard deviations on Fig. 9, its delta_sol / delta_c against
its s on Fig. 10. Fig. 10 also marks the s of the paper's experiments (Tables
1, 2 and 4) along its bottom.

Reads STUDY_DIR/study.csv and STUDY_DIR/b*/seed*/curve.csv. Exit status 3 if
matplotlib or numpy is missing, 1 with one line on standard error otherwise.
"""

import glob
import os
import sys

try:
    import numpy as np
    import matplotlib
    import matplotlib.ticker

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_tables  # noqa: E402

PAPER = dict(color="grey", mfc="none", ls="none")


def table7_rows(sizes):
    """The rows of Table 7 for the sizes b [m] of the study, in size order;
    [] unless every size of the study is one of the table's."""
    try:
        table = paper_tables.read_table7()
    except OSError:
        return []
    rows = [table.get(int(round(b * 1000))) for b in sorted(sizes)]
    if any(r is None for r in rows):
        return []
    return [{k: float(v) for k, v in r.items()} for r in rows]


def read_csv(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def size_colours(sizes):
    cmap = plt.get_cmap("viridis")
    n = max(len(sizes) - 1, 1)
    return {b: cmap(0.9 * i / n) for i, b in enumerate(sorted(sizes))}


def fig7(directory, study):
    sizes = list(study["b"])
    colours = size_colours(sizes)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for b in sorted(sizes):
        label = f"b = {b:g} m"
        for path in sorted(glob.glob(os.path.join(directory, f"b{b:.10g}", "seed*", "curve.csv"))):
            curve = read_csv(path)
            u = curve["displacement"] * 1e3
            s = curve["stress"] * 1e-6
            for ax in axes:
                ax.plot(u, s, color=colours[b], lw=0.8, label=label)
            label = None
    paper = table7_rows(sizes)
    for ax in axes:
        if paper:
            ax.plot([r["delta_c_um"] * 1e-3 for r in paper], [r["sigma_p_MPa"] for r in paper],
                    marker="s", ms=5, label=r"Table 7: $(\delta_c, \sigma_p)$", **PAPER)
            ax.plot([r["delta_u_um"] * 1e-3 for r in paper], [0.3] * len(paper),
                    marker="v", ms=5, label=r"Table 7: $\delta_u$", **PAPER)
        ax.set_xlabel("displacement [mm]")
        ax.set_ylabel("stress [MPa]")
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0)
    axes[0].set_xlim(left=0)
    axes[1].set_xscale("log")
    axes[1].set_xlim(left=1e-4)
    axes[0].legend(fontsize=8)
    axes[0].set_title("linear displacement", fontsize=10)
    axes[1].set_title("logarithmic displacement", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "fig7_curves.png"), dpi=120)
    plt.close(fig)


def error_bars(ax, x, mean, cv, marker_style="o", **style):
    sd = np.abs(cv * mean)
    lower = np.minimum(2 * sd, 0.999 * mean)  # stay positive on a log axis
    ax.errorbar(x, mean, yerr=[lower, 2 * sd], capsize=3, marker=marker_style, ms=4, **style)


def fig9(directory, study):
    b = study["b"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    error_bars(axes[0], b, study["sigma_p_mean"] * 1e-6, study["sigma_p_cv"], color="black", label=r"$\sigma_p$")
    axes[0].set_ylabel(r"peak stress $\sigma_p$ [MPa]")
    error_bars(axes[1], b, study["delta_c_mean"] * 1e3, study["delta_c_cv"], color="tab:blue", label=r"$\delta_c$")
    error_bars(axes[1], b, study["delta_u_mean"] * 1e3, study["delta_u_cv"], color="tab:red", label=r"$\delta_u$")
    axes[1].set_ylabel("displacement [mm]")
    paper = table7_rows(b)
    if paper:
        pb = np.array([r["b_mm"] * 1e-3 for r in paper])
        for ax, mean, cv, scale, name in (
                (axes[0], "sigma_p_MPa", "sigma_p_CV_pct", 1.0, r"$\sigma_p$"),
                (axes[1], "delta_c_um", "delta_c_CV_pct", 1e-3, r"$\delta_c$"),
                (axes[1], "delta_u_um", "delta_u_CV_pct", 1e-3, r"$\delta_u$")):
            m = np.array([r[mean] * scale for r in paper])
            c = np.array([r[cv] * 0.01 for r in paper])
            error_bars(ax, pb * 1.04, m, c, marker_style="s", label=f"Table 7 {name}", **PAPER)
    for ax in axes:
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_formatter(matplotlib.ticker.LogFormatter(labelOnlyBase=False, minor_thresholds=(2, 0.5)))
            axis.set_minor_formatter(matplotlib.ticker.LogFormatter(labelOnlyBase=False, minor_thresholds=(2, 0.5)))
        ax.set_xlabel("size b [m]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    axes[0].set_title(r"size effect of $\sigma_p$ (mean $\pm$ 2 sd)", fontsize=10)
    axes[1].set_title(r"$\delta_c$ and $\delta_u$ (mean $\pm$ 2 sd)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "fig9_size_effect.png"), dpi=120)
    plt.close(fig)


def experiments_rug(ax):
    """The s of the paper's experiments (Tables 1, 2, 4; they give no
    delta_50 / delta_c) as ticks along the bottom of a Fig. 10."""
    markers = ("|", "x", "+")
    for (label, values), marker in zip(paper_tables.experimental_s().items(), markers):
        ax.plot(values, [0.02] * len(values), ls="none", marker=marker, ms=8, color="tab:blue",
                transform=ax.get_xaxis_transform(), label=f"s of {label}")
    ax.legend(fontsize=7, loc="upper left")


def fig10_axes(ax, title):
    """The frame of a Fig. 10: the class bounds (1 and 1.4 dashed, s = 0.7 and
    1.5 dotted), the s of the experiments, log s, labels and @p title."""
    for y in (1.0, 1.4):
        ax.axhline(y, color="grey", ls="--", lw=0.8)
    for x in (0.7, 1.5):
        ax.axvline(x, color="grey", ls=":", lw=0.8)
    experiments_rug(ax)
    ax.set_xscale("log")
    ax.set_xlabel("brittleness number s (from the mean $\\sigma_p$)")
    ax.set_ylabel(r"$\delta_{50} / \delta_c$")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3, which="both")


def fig10(directory, study):
    s = study["s"]
    ratio = study["delta_50_mean"] / study["delta_c_mean"]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(s, ratio, "o-", color="black")
    for x, y, b in zip(s, ratio, study["b"]):
        ax.annotate(f"{b:g} m", (x, y), xytext=(4, 4), textcoords="offset points", fontsize=7)
    paper = table7_rows(study["b"])
    if paper:
        ax.plot([r["s_printed"] for r in paper], [r["delta_sol_um"] / r["delta_c_um"] for r in paper],
                marker="s", ms=5, label=r"Table 7: $\delta_{sol}/\delta_c$", **PAPER)
        ax.legend(fontsize=8)
    fig10_axes(ax, r"$\delta_{50}/\delta_c$ against s (class bounds dashed)")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "fig10_ductility.png"), dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print("usage: plot_study.py STUDY_DIR", file=sys.stderr)
        return 1
    directory = sys.argv[1]
    study = read_csv(os.path.join(directory, "study.csv"))
    fig7(directory, study)
    fig9(directory, study)
    fig10(directory, study)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as error:  # one line, not a traceback
        print(f"plot_study.py: {type(error).__name__}: {error}", file=sys.stderr)
        sys.exit(1)
