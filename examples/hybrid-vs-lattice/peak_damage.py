#!/usr/bin/env python3
"""Where the full lattice's pre-peak nonlinearity lies (issue 4, delta_c).

For a full-lattice run directory (fields.pvd with lattice frames), at the
field frame nearest the peak displacement delta_c (summary.json):
- the damaged bars (state >= 1) whose midpoint lies inside a central band of
  height h = f b, for each band fraction f, against those outside it;
- the elongation of the central band and of the rest, from the mean u_y of
  the node rows at the band's ends, and their nonlinear parts: the
  elongation at the peak frame minus the elongation of the first frame
  (nearly elastic; its damaged bars are reported) scaled by the stress
  ratio. The rest is what a
  hybrid with that band replaces by an elastic far field; its nonlinear
  elongation is the part of delta_c the hybrid cannot have. The same for the
  lattice-only part of the band, h - 2 w (in the hybrid the overlaps' bars
  are elastic too): delta_c minus the nonlinear elongation outside it is the
  delta_c a hybrid would have if its lattice-only part behaved as the same
  region of the full lattice ("predicted").

    python3 peak_damage.py RUN_DIR [RUN_DIR ...] [--bands 0.2 0.3 0.5 0.8]
                           [--json OUT.json]

Prints one line per run and band; with --json writes the numbers.
"""
import argparse
import json
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "../../scripts"))
import ldemfem_vtu  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("runs", nargs="+")
ap.add_argument("--bands", type=float, nargs="+", default=[0.2, 0.3, 0.5, 0.8])
ap.add_argument("--overlap-modules", type=int, default=4,
                help="overlap width w of the hybrids in modules: the lattice-only part of a band h "
                     "is h - 2 w (the overlaps' bars are elastic in the hybrid)")
ap.add_argument("--json")
a = ap.parse_args()


def lattice_frames(run):
    return [f for _, part, f in ldemfem_vtu.read_pvd(os.path.join(run, "fields.pvd"))
            if os.path.basename(f).startswith("lattice")]


def row_mean_uy(grid, y, tol):
    rows = np.abs(grid["points"][:, 1] - y) < tol
    return float(grid["point"]["displacement"][rows, 1].mean())


results = []
for run in a.runs:
    s = json.load(open(os.path.join(run, "summary.json")))
    r = s["results"]
    frames = lattice_frames(run)
    grids = {}

    def grid(f):
        if f not in grids:
            grids[f] = ldemfem_vtu.read_vtu(f)
        return grids[f]

    # Frame nearest the peak; the first undamaged frame is the elastic one.
    disp = []
    for f in frames:
        g = ldemfem_vtu.read_vtu(f)
        disp.append((float(g["field"]["displacement"]), f))
    peak_u, peak_f = min(disp, key=lambda d: abs(d[0] - r["delta_c"]))
    # The reference for the elastic part: the first frame (its damaged bars
    # are counted; it is at most a tenth of the peak displacement).
    elastic = min(disp)
    gp = grid(peak_f)
    ge = grid(elastic[1])
    pts = gp["points"]
    H = float(pts[:, 1].max() - pts[:, 1].min())
    L = H / s["model"]["modules"][1]
    y_min = float(pts[:, 1].min())
    mid = 0.5 * (pts[gp["connectivity"][:, 0], 1] + pts[gp["connectivity"][:, 1], 1]) - y_min
    damaged = gp["cell"]["state"] >= 1
    n_damaged = int(damaged.sum())
    sigma_peak = float(gp["field"]["stress"])
    for fb in a.bands:
        n_h = round(fb * H / L)
        h = n_h * L
        y0 = y_min + 0.5 * round((H - h) / L) * L
        y1 = y0 + h
        inside = (mid >= y0 - y_min) & (mid <= y1 - y_min)
        tol = 1e-6 * L
        band = row_mean_uy(gp, y1, tol) - row_mean_uy(gp, y0, tol)
        total = row_mean_uy(gp, y_min + H, tol) - row_mean_uy(gp, y_min, tol)
        row = {
            "run": run, "band_fraction": fb, "band_height": h,
            "frame_displacement": peak_u, "delta_c": r["delta_c"], "sigma_p": r["sigma_p"],
            "frame_stress": sigma_peak, "damaged_bars": n_damaged,
            "damaged_inside": int((damaged & inside).sum()),
            "damaged_outside": int((damaged & ~inside).sum()),
            "band_elongation": band, "outside_elongation": total - band,
        }
        if True:
            scale = sigma_peak / float(ge["field"]["stress"])
            band_e = (row_mean_uy(ge, y1, tol) - row_mean_uy(ge, y0, tol)) * scale
            total_e = (row_mean_uy(ge, y_min + H, tol) - row_mean_uy(ge, y_min, tol)) * scale
            row.update({
                "elastic_frame_displacement": elastic[0],
                "elastic_frame_stress": float(ge["field"]["stress"]),
                "elastic_frame_damaged": int((ge["cell"]["state"] >= 1).sum()),
                "band_nonlinear": band - band_e,
                "outside_nonlinear": (total - band) - (total_e - band_e),
                "total_nonlinear": total - total_e,
            })
        # The lattice-only part of the band, h - 2 w.
        h_free = h - 2 * a.overlap_modules * L
        f0, f1 = y0 + a.overlap_modules * L, y1 - a.overlap_modules * L
        band_free = row_mean_uy(gp, f1, tol) - row_mean_uy(gp, f0, tol)
        band_free_e = (row_mean_uy(ge, f1, tol) - row_mean_uy(ge, f0, tol)) * scale
        free_inside = (mid >= f0 - y_min) & (mid <= f1 - y_min)
        row.update({
            "lattice_only_height": h_free,
            "damaged_lattice_only": int((damaged & free_inside).sum()),
            "nonlinear_outside_lattice_only": row["total_nonlinear"] - (band_free - band_free_e),
        })
        row["predicted_hybrid_delta_c"] = peak_u - row["nonlinear_outside_lattice_only"]
        results.append(row)
        print("%s band %.2g b: frame u = %.1f um (delta_c %.1f um), stress %.3f MPa; damaged bars %d: "
              "%d inside, %d outside (%.0f %%); elongation band %.1f um, outside %.1f um; nonlinear: "
              "total %.1f um, band %.1f um, outside %.1f um (%.0f %% of it); reference frame u = %.1f um, "
              "%d damaged bars" % (
                  run, fb, peak_u * 1e6, r["delta_c"] * 1e6, sigma_peak / 1e6, n_damaged,
                  row["damaged_inside"], row["damaged_outside"],
                  100.0 * row["damaged_outside"] / max(n_damaged, 1), band * 1e6, (total - band) * 1e6,
                  row["total_nonlinear"] * 1e6, row["band_nonlinear"] * 1e6,
                  row["outside_nonlinear"] * 1e6,
                  100.0 * row["outside_nonlinear"] / row["total_nonlinear"],
                  row["elastic_frame_displacement"] * 1e6, row["elastic_frame_damaged"]),
              flush=True)
        print("    lattice-only part h - 2 w = %.3g m: %d damaged bars in it; nonlinear elongation "
              "outside it %.1f um; predicted hybrid delta_c %.1f um" % (
                  h_free, row["damaged_lattice_only"], row["nonlinear_outside_lattice_only"] * 1e6,
                  row["predicted_hybrid_delta_c"] * 1e6), flush=True)
if a.json:
    json.dump(results, open(a.json, "w"), indent=1)
