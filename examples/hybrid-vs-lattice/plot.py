#!/usr/bin/env python3
"""Figures of the hybrid-vs-lattice runs for doc/hybrid.md.

    python3 plot.py [--out OUTPUT_DIR] [--figures ../../doc/figures]

- hybrid-curves.png: stress against displacement, full lattice and hybrids
  (seed 1) at every size that has been run;
- hybrid-damage.png: the last field frame of the full lattice and of the
  hybrid with the narrowest band (seed 1) at the largest size: damaged bars
  coloured by damage, broken bars black, the FE cells of the far fields drawn
  beside the lattice band.
Reads what run.py wrote under OUTPUT_DIR (b<size>/<model>/seed1).
"""
import argparse
import csv
import glob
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
ap.add_argument("--out", default=os.path.join(here, "output"))
ap.add_argument("--figures", default=os.path.join(here, "../../doc/figures"))
a = ap.parse_args()
os.makedirs(a.figures, exist_ok=True)


def last_frames(run):
    frames = ldemfem_vtu.read_pvd(os.path.join(run, "fields.pvd"))
    t_last = max(t for t, _, _ in frames)
    return [f for t, _, f in frames if t == t_last]


def curve(run):
    rows = list(csv.DictReader(open(os.path.join(run, "curve.csv"))))
    return (np.array([float(r["displacement"]) for r in rows]),
            np.array([float(r["stress"]) for r in rows]))


sizes = sorted(float(os.path.basename(d)[1:]) for d in glob.glob(os.path.join(a.out, "b*"))
               if os.path.basename(d)[1:].replace(".", "", 1).isdigit())
models = lambda b: sorted(os.path.basename(m) for m in glob.glob(os.path.join(a.out, "b%g" % b, "*")))

# Curves.
fig, axes = plt.subplots(1, len(sizes), figsize=(5.2 * len(sizes), 4), squeeze=False)
for ax, b in zip(axes[0], sizes):
    for m in models(b):
        run = os.path.join(a.out, "b%g" % b, m, "seed1")
        if not os.path.exists(os.path.join(run, "curve.csv")):
            continue
        u, s = curve(run)
        ax.plot(u * 1e6, s / 1e6, "k-" if m == "full_lattice" else "-", lw=1.6 if m == "full_lattice" else 1.0,
                label=m.replace("_", " ").replace("hybrid band", "hybrid, band"))
    ax.set_title("b = %g m, seed 1" % b)
    ax.set_xlabel("displacement [um]")
    ax.set_ylabel("stress [MPa]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(a.figures, "hybrid-curves.png"), dpi=120)
print("wrote", os.path.join(a.figures, "hybrid-curves.png"))

# Damage: full lattice beside the narrowest hybrid, largest size.
b = sizes[-1]
hybrids = [m for m in models(b) if m.startswith("hybrid")]
if hybrids:
    narrow = min(hybrids, key=lambda m: float(m.split("_")[2]))
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.6))
    for ax, m in zip(axes, ["full_lattice", narrow]):
        run = os.path.join(a.out, "b%g" % b, m, "seed1")
        files = last_frames(run)
        lattice = [f for f in files if os.path.basename(f).startswith("lattice")][0]
        g = ldemfem_vtu.read_vtu(lattice)
        fe = [f for f in files if os.path.basename(f).startswith("fe_")]
        y_shift = 0.0
        if fe:
            quads = np.concatenate([ldemfem_vtu.read_far_field(f)["quads"] for f in fe])
            ax.add_collection(PolyCollection(quads, facecolors="none", edgecolors="0.55", linewidths=0.25))
            # The lattice band sits between the far fields: its bottom is the
            # lower far field's overlap, (H - h) / 2 with H the FE's top.
            H = quads[:, :, 1].max()
            y_shift = 0.5 * (H - (g["points"][:, 1].max() - g["points"][:, 1].min()))
            h = g["points"][:, 1].max()
            ax.add_patch(plt.Rectangle((0, y_shift), quads[:, :, 0].max(), h, fill=False, ec="tab:blue", lw=1.0))
        pts = g["points"][:, :2] + np.array([0.0, y_shift])
        state, damage = g["cell"]["state"], g["cell"]["damage"]
        conn = g["connectivity"]
        on = state >= 1
        segs = pts[conn[on]]
        col = LineCollection(segs, array=damage[on], cmap="viridis", clim=(0, 1), linewidths=0.4)
        ax.add_collection(col)
        broken = state == 2
        ax.add_collection(LineCollection(pts[conn[broken]], colors="k", linewidths=0.8))
        ax.set_aspect("equal")
        ax.set_xlim(-0.01 * b, 1.01 * b)
        ax.set_ylim(-0.01 * b, 1.01 * b)
        ax.set_title("%s: %d damaged, %d broken bars" % (m.replace("_", " "), on.sum(), broken.sum()), fontsize=9)
        ax.set_xlabel("x [m]")
    fig.colorbar(col, ax=axes, shrink=0.7, label="damage")
    fig.savefig(os.path.join(a.figures, "hybrid-damage.png"), dpi=130)
    print("wrote", os.path.join(a.figures, "hybrid-damage.png"))
