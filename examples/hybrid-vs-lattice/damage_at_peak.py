#!/usr/bin/env python3
"""The damage at the peak: the full lattice beside the hybrid with its calibrated far field.

    python3 damage_at_peak.py FULL_RUN HYBRID_RUN [--out FIGURE.png]

Each run directory needs fields.pvd with a field frame near its own peak
displacement delta_c (summary.json): run it with `Output/Field interval` a
tenth of its delta_c, so that the tenth frame is at the peak. The figure of
doc/hybrid.md section 10 (b = 0.5 m, seed 1; delta_c from a first run of each):

    S="--set Study/Sizes= --set Study/Realizations=1 --set Specimen/Width=0.5 --set Specimen/Height=0.5"
    ldemfem prms/size-effect.prm $S --set "Output/Field interval=1.977e-5" --set "Output directory=peak/lattice"
    ldemfem prms/size-effect.prm $S --set Coupling/Enabled=true \
        --set "Output/Field interval=1.913e-5" --set "Output directory=peak/hybrid"
    python3 examples/hybrid-vs-lattice/damage_at_peak.py peak/lattice peak/hybrid

At the frame nearest delta_c it draws
- left, the full lattice: every damaged bar coloured by its damage 1 - s
  (s the secant factor, doc/model.md section 3), broken bars black;
- right, the hybrid: the same for its lattice band, and the far fields' FE
  cells coloured by their damage d (doc/hybrid.md section 10), on the same
  scale, the band's outline in blue;
- third, along the height, the damage as the far field defines it, the
  loss of secant modulus in uniaxial tension, d(y) = 1 - (sigma / eps(y)) /
  (sigma_1 / eps_1(y)): eps(y) the strain of a slice of 10 modules from the
  mean u_y of its end rows of nodes at the peak frame, eps_1(y) the same at
  the first frame (elastic), sigma and sigma_1 the stresses then; for the
  full lattice and the hybrid's band, beside the far field's cells' d (mean
  per slice).
A bar's damage 1 - s and a cell's d are not the same measure (a bar carries
load in one direction, and most bars are not damaged where the modulus has
fallen by half), which is why the third panel compares like with like.
Prints, per model, the frame, the damaged bars, the far field's largest and
mean cell damage, and the profiles.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "../../scripts"))
import ldemfem_vtu  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("full_run")
ap.add_argument("hybrid_run")
ap.add_argument("--out", default=os.path.join(here, "../../doc/figures/hybrid-damage-peak.png"))
a = ap.parse_args()


def frame_at_peak(run):
    """The files of the field frame nearest delta_c, and its displacement."""
    delta_c = json.load(open(os.path.join(run, "summary.json")))["results"]["delta_c"]
    rows = list(csv.DictReader(open(os.path.join(run, "curve.csv"))))
    t = np.array([float(r["time"]) for r in rows])
    u = np.array([float(r["displacement"]) for r in rows])
    frames = ldemfem_vtu.read_pvd(os.path.join(run, "fields.pvd"))
    times = sorted({f[0] for f in frames})
    u_of = {time: float(np.interp(time, t, u)) for time in times}
    best = min(times, key=lambda time: abs(u_of[time] - delta_c))
    return [f for time, _, f in frames if time == best], u_of[best], delta_c


def stress_at(run, time):
    rows = list(csv.DictReader(open(os.path.join(run, "curve.csv"))))
    return float(np.interp(time, [float(r["time"]) for r in rows], [float(r["stress"]) for r in rows]))


def row_means(g, L):
    """Mean u_y of the corner rows of nodes (y a multiple of the module L): heights, means."""
    y = g["points"][:, 1]
    uy = g["point"]["displacement"][:, 1]
    k = np.rint(y / L)
    corner = np.abs(y - k * L) < 1e-9 * L
    rows = np.unique(k[corner])
    return rows * L, np.array([uy[corner & (k == r)].mean() for r in rows])


def strain_profile(first, peak, L, window=10):
    """Mid-heights and strains of slices of `window` modules, at two frames."""
    y, u1 = row_means(first, L)
    _, u = row_means(peak, L)
    j = np.arange(0, len(y) - window, window)
    return 0.5 * (y[j] + y[j + window]), (u[j + window] - u[j]) / (y[j + window] - y[j]), \
        (u1[j + window] - u1[j]) / (y[j + window] - y[j])


def first_and_peak(run):
    frames = ldemfem_vtu.read_pvd(os.path.join(run, "fields.pvd"))
    t0 = min(f[0] for f in frames)
    files, u, delta_c = frame_at_peak(run)
    first = [f for t, _, f in frames if t == t0 and os.path.basename(f).startswith("lattice")][0]
    peak = [f for f in files if os.path.basename(f).startswith("lattice")][0]
    t_peak = [t for t, _, f in frames if f == peak][0]
    return ldemfem_vtu.read_vtu(first), ldemfem_vtu.read_vtu(peak), stress_at(run, t0), stress_at(run, t_peak)


fig, axes = plt.subplots(1, 3, figsize=(15, 5.2), gridspec_kw={"width_ratios": [1, 1, 0.8]},
                         constrained_layout=True)
band = None
far_field_cells = None
for ax, run, name in zip(axes[:2], [a.full_run, a.hybrid_run], ["full lattice", "hybrid"]):
    files, u, delta_c = frame_at_peak(run)
    lattice = [f for f in files if os.path.basename(f).startswith("lattice")][0]
    g = ldemfem_vtu.read_vtu(lattice)
    pts = g["points"][:, :2].copy()
    fe = [f for f in files if os.path.basename(f).startswith("fe_")]
    b = pts[:, 0].max() - pts[:, 0].min()
    text = ""
    if fe:
        quads, d = np.empty((0, 4, 2)), np.empty(0)
        for f in fe:
            fe_grid = ldemfem_vtu.read_far_field(f)
            q, dd = fe_grid["quads"], fe_grid["cell"]["damage"]
            quads, d = np.concatenate([quads, q]), np.concatenate([d, dd])
        ax.add_collection(PolyCollection(quads, array=d, cmap="viridis", clim=(0, 1),
                                         edgecolors="0.7", linewidths=0.15))
        # The band's nodes are written in the band's own coordinates; it sits
        # in the middle of the specimen (the far fields span the height).
        H = quads[:, :, 1].max()
        h = pts[:, 1].max() - pts[:, 1].min()
        pts[:, 1] += 0.5 * (H - h) - pts[:, 1].min()
        band = (0.5 * (H - h), 0.5 * (H + h))
        ax.add_patch(plt.Rectangle((0, band[0]), b, h, fill=False, ec="tab:blue", lw=1.0))
        text = "; far field: largest d %.3f, mean %.3f" % (d.max(), d.mean())
        far_field_cells = (quads[:, :, 1].mean(axis=1), d)
    state, damage = g["cell"]["state"], g["cell"]["damage"]
    conn = g["connectivity"]
    on = state >= 1
    col = LineCollection(pts[conn[on]], array=damage[on], cmap="viridis", clim=(0, 1), linewidths=0.4)
    ax.add_collection(col)
    broken = state == 2
    ax.add_collection(LineCollection(pts[conn[broken]], colors="k", linewidths=0.8))
    ax.set_aspect("equal")
    ax.set_xlim(-0.01 * b, 1.01 * b)
    ax.set_ylim(-0.01 * b, 1.01 * b)
    ax.set_title("%s, u = %.1f um (delta_c %.1f um)\n%d damaged, %d broken bars"
                 % (name, u * 1e6, delta_c * 1e6, on.sum(), broken.sum()), fontsize=8)
    ax.set_xlabel("x [m]")
    mid = pts[conn[on]].mean(axis=1)[:, 1]
    if band is not None:
        inside = ((mid > band[0]) & (mid < band[1])).sum()
        print("%s: frame at %.1f um (delta_c %.1f um), %d damaged bars, %d inside the band%s"
              % (name, u * 1e6, delta_c * 1e6, on.sum(), inside, text))
    else:
        print("%s: frame at %.1f um (delta_c %.1f um), %d damaged bars" % (name, u * 1e6, delta_c * 1e6, on.sum()))
fig.colorbar(col, ax=axes[:2], shrink=0.7, label="damage (bars: 1 - s; far field cells: d)")

# The modulus loss along the height.
ax = axes[2]
L = None
for run, name, style in [(a.full_run, "full lattice", "k-"), (a.hybrid_run, "hybrid, lattice band", "C1o-")]:
    first, peak, s1, s = first_and_peak(run)
    if L is None:
        xs = np.unique(np.round(first["points"][:, 0], 12))
        L = float(np.min(np.diff(xs))) * 2  # corners and centres alternate in x
    y, eps, eps1 = strain_profile(first, peak, L, window=10 if run == a.full_run else 4)
    d = 1.0 - (s / eps) / (s1 / eps1)
    if run == a.hybrid_run and band is not None:
        y = y + band[0]
    ax.plot(d, y, style, lw=1.2, ms=3, label=name)
    print("%s: d(y) from strains: %s" % (name, " ".join("%.3f" % v for v in d)))
if far_field_cells is not None:
    yc, dc = far_field_cells
    edges = np.linspace(0.0, yc.max() + 1e-12, 21)
    which = np.digitize(yc, edges)
    ym = [yc[which == k].mean() for k in np.unique(which)]
    dm = [dc[which == k].mean() for k in np.unique(which)]
    outside = [(u, v) for u, v in zip(ym, dm) if band is None or not (band[0] < u < band[1])]
    ax.plot([v for _, v in outside], [u for u, _ in outside], "C0s", ms=3, label="hybrid, far field cells")
ax.set_xlim(0, 1)
ax.set_xlabel("d = loss of secant modulus")
ax.set_ylabel("y [m]")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
ax.set_title("at the peak, along the height", fontsize=9)
fig.savefig(a.out, dpi=130)
print("wrote", a.out)
