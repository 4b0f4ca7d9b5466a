#!/usr/bin/env python3
"""Figures of one ldemfem run, drawn into its output directory.

    python3 scripts/plot_run.py OUTPUT_DIR

curve.png: the stress-displacement curve (curve.csv) with sigma_p, delta_c,
delta_u and delta_50 of summary.json marked.
damage.png: the final bar states (the last lattice data set of fields.pvd)
seen along z. Up to 200,000 bars, every bar is drawn, coloured like Fig. 5 of
the paper: cyan undamaged, orange damaged, red broken. Above that (b > 0.5 m
at one module thickness) single bars would blur into a moire pattern, so the
figure is a map of damage density instead: per module of the lattice, the
share of its bars (by midpoint) that are damaged or broken, with the broken
bars drawn on top in red.
far-field-law.png (a hybrid with Coupling/Far field law = damage whose law
was calibrated in this run): the calibration specimen's stress against its
gauge strain (far-field-calibration.csv) beside the far field's secant
(1 - d) E0 eps, and d(kappa) (far-field-law.csv).

Exit status 3 if matplotlib or numpy is missing (ldemfem then prints a
one-line notice), 1 with one line on standard error for any other failure.
"""

import json
import os
import sys

try:
    import numpy as np
    import matplotlib
    import matplotlib.colors

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
except ImportError:
    sys.exit(3)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ldemfem_vtu  # noqa: E402

COLOURS = ("#00c8e6", "#ff9900", "#e00000")  # undamaged, damaged, broken
LABELS = ("undamaged", "damaged", "broken")


def read_curve(path):
    """The columns of curve.csv by name (numpy arrays)."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def plot_curve(directory):
    curve = read_curve(os.path.join(directory, "curve.csv"))
    with open(os.path.join(directory, "summary.json")) as f:
        summary = json.load(f)
    r = summary.get("results", {})
    u = curve["displacement"] * 1e6
    s = curve["stress"] * 1e-6
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(u, s, color="black", lw=1.2)
    sigma_p = (r.get("sigma_p") or 0) * 1e-6
    marks = [
        ("delta_c", "tab:blue", r"$\delta_c$"),
        ("delta_50", "tab:green", r"$\delta_{50}$"),
        ("delta_u", "tab:red", r"$\delta_u$"),
    ]
    ax.axhline(sigma_p, color="grey", ls=":", lw=0.8)
    ax.annotate(rf"$\sigma_p$ = {sigma_p:.3g} MPa", (0, sigma_p), xytext=(4, 4),
                textcoords="offset points", fontsize=9, color="grey")
    for key, colour, label in marks:
        value = r.get(key)
        if value is None or not np.isfinite(value):
            continue
        ax.axvline(value * 1e6, color=colour, ls="--", lw=0.9,
                   label=f"{label} = {value * 1e6:.4g} µm")
    ax.plot([(r.get("delta_c") or 0) * 1e6], [sigma_p], "o", color="tab:blue", ms=4)
    ax.set_xlabel("displacement of the upper face [µm]")
    ax.set_ylabel("mean stress at the lower support [MPa]")
    modules = summary.get("model", {}).get("modules")
    title = "stress-displacement"
    if modules:
        title += f" ({modules[0]}x{modules[1]}x{modules[2]} modules)"
    ax.set_title(title, fontsize=10)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=min(0, s.min()))
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "curve.png"), dpi=120)
    plt.close(fig)


def density_map(ax, fig, xy, ends, state, box, directory):
    """Damage density per module (share of the bars, by midpoint, damaged or
    broken) as an image, the broken bars drawn on top."""
    x0, y0, x1, y1 = box
    modules = None
    try:
        with open(os.path.join(directory, "summary.json")) as f:
            modules = json.load(f).get("model", {}).get("modules")
    except (OSError, ValueError):
        pass
    length = np.median(np.linalg.norm(xy[ends[:, 1]] - xy[ends[:, 0]], axis=1))
    nx = int(modules[0]) if modules else max(1, int(round((x1 - x0) / length)))
    ny = int(modules[1]) if modules else max(1, int(round((y1 - y0) / length)))
    mid = 0.5 * (xy[ends[:, 0]] + xy[ends[:, 1]])
    # Bar midpoints lie on multiples of a quarter module: bins shifted by an
    # eighth never split a set of them by round-off (no striped columns).
    ix = np.clip(np.floor((mid[:, 0] - x0) / (x1 - x0) * nx + 0.125).astype(int), 0, nx - 1)
    iy = np.clip(np.floor((mid[:, 1] - y0) / (y1 - y0) * ny + 0.125).astype(int), 0, ny - 1)
    cell = iy * nx + ix
    total = np.bincount(cell, minlength=nx * ny)
    hit = np.bincount(cell[state > 0], minlength=nx * ny)
    density = np.divide(hit, total, out=np.zeros(nx * ny), where=total > 0).reshape(ny, nx)
    image = ax.imshow(density, origin="lower", extent=(x0, x1, y0, y1), cmap="Oranges",
                      vmin=0.0, vmax=max(0.05, float(density.max())), interpolation="nearest")
    broken = ends[state == 2]
    if len(broken):
        segments = np.stack([xy[broken[:, 0]], xy[broken[:, 1]]], axis=1)
        ax.add_collection(LineCollection(segments, colors=COLOURS[2], linewidths=0.4, zorder=3))
    bar = fig.colorbar(image, ax=ax, fraction=0.04, pad=0.02)
    bar.set_label("damaged or broken share of the bars per module", fontsize=8)


def plot_damage(directory):
    pvd = os.path.join(directory, "fields.pvd")
    if not os.path.exists(pvd):
        return
    lattice = [e for e in ldemfem_vtu.read_pvd(pvd)
               if e[1] == 0 and os.path.basename(e[2]).startswith("lattice")]
    if not lattice:
        return
    grid = ldemfem_vtu.read_vtu(lattice[-1][2])
    xy = grid["points"][:, :2]
    ends = grid["connectivity"]
    state = grid["cell"]["state"]
    x0, y0 = xy.min(axis=0)
    x1, y1 = xy.max(axis=0)
    n_bars = len(state)
    width = 6.0
    fig, ax = plt.subplots(figsize=(width, width * max(0.2, (y1 - y0) / max(x1 - x0, 1e-30)) + 0.6))
    counts = [int(np.count_nonzero(state == k)) for k in range(3)]
    if n_bars > 200_000:
        density_map(ax, fig, xy, ends, state, (x0, y0, x1, y1), directory)
    else:
        lw = max(0.2, min(1.5, 60.0 / np.sqrt(max(n_bars, 1))))
        for k in range(3):
            chosen = ends[state == k]
            if len(chosen) == 0:
                continue
            segments = np.stack([xy[chosen[:, 0]], xy[chosen[:, 1]]], axis=1)
            ax.add_collection(LineCollection(segments, colors=COLOURS[k], linewidths=lw * (1 + k), zorder=1 + k))
    handles = [plt.Line2D([], [], color=COLOURS[k], lw=3, label=f"{LABELS[k]} ({counts[k]})") for k in range(3)]
    if n_bars > 200_000:  # the map's colours are densities: only the broken bars are lines
        handles = [plt.Line2D([], [], color="none", label=f"{LABELS[k]} ({counts[k]})") for k in range(2)] + handles[2:]
    ax.legend(handles=handles, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.02), ncol=3, frameon=False)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    u = grid["field"].get("displacement")
    what = "damage per module, broken bars in red" if n_bars > 200_000 else "bar states"
    ax.set_title(what + (f" at u = {u * 1e6:.4g} µm" if u is not None else ""), fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "damage.png"), dpi=150)
    plt.close(fig)


def plot_far_field_law(directory):
    samples_path = os.path.join(directory, "far-field-calibration.csv")
    law_path = os.path.join(directory, "far-field-law.csv")
    if not (os.path.exists(samples_path) and os.path.exists(law_path)):
        return
    samples = np.genfromtxt(samples_path, delimiter=",", names=True)
    law = np.genfromtxt(law_path, delimiter=",", names=True)
    eps, sigma = samples["strain"], samples["stress_pa"]
    peak = int(np.argmax(sigma))
    # E0 from the samples' own secant column: sigma = (1 - secant) E0 eps.
    with np.errstate(divide="ignore", invalid="ignore"):
        e0 = np.nanmedian(sigma / (eps * (1.0 - samples["secant_damage"])))
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(eps * 1e6, sigma / 1e6, color="0.6", lw=1, label="lattice, gauge over the middle half")
    a.plot(law["strain"] * 1e6, (1 - law["damage"]) * e0 * law["strain"] / 1e6,
           color="C0", lw=1.5, label="far field: (1 - d) E0 eps to the peak")
    a.plot(eps[peak] * 1e6, sigma[peak] / 1e6, "o", color="C3", label="peak")
    a.set_xlabel("strain [1e-6]")
    a.set_ylabel("stress [MPa]")
    a.legend(fontsize=8)
    b.plot(law["strain"] * 1e6, law["damage"], color="C0")
    b.axvline(law["strain"][-1] * 1e6, color="C3", lw=0.8, ls="--")
    b.text(law["strain"][-1] * 1e6, 0.02, " d held past the peak", color="C3", fontsize=8)
    b.set_xlabel("largest principal strain kappa [1e-6]")
    b.set_ylabel("damage d(kappa)")
    fig.suptitle("far field's damage law calibrated on the lattice (E0 = %.1f GPa)" % (e0 / 1e9))
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "far-field-law.png"), dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print("usage: plot_run.py OUTPUT_DIR", file=sys.stderr)
        return 1
    directory = sys.argv[1]
    plot_curve(directory)
    plot_damage(directory)
    plot_far_field_law(directory)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as error:  # one line, not a traceback
        print(f"plot_run.py: {type(error).__name__}: {error}", file=sys.stderr)
        sys.exit(1)
