#!/usr/bin/env python3
"""Hybrid (lattice band + FE far field) against the full lattice, to failure.

For each size b and seed, runs the default granite specimen as a full lattice
and as hybrids with lattice bands of the given fractions of the height
(Coupling/Enabled, overlaps of Coupling/Overlap width), then prints the mean
and CV of sigma_p, the mean delta_c and delta_u, the class by s, and the mean
loop wall time with the speed-up against the full lattice (all measured in
this one script run).

    python3 run.py [path/to/ldemfem] [--sizes 0.2] [--seeds 4] [--bands 0.5 0.8]
                   [--overlap-modules 4]
"""
import argparse
import json
import os
import statistics
import subprocess

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("ldemfem", nargs="?", default=os.path.join(here, "../../build/bin/ldemfem"))
ap.add_argument("--sizes", type=float, nargs="+", default=[0.2])
ap.add_argument("--seeds", type=int, default=4)
ap.add_argument("--bands", type=float, nargs="+", default=[0.5, 0.8])
ap.add_argument("--overlap-modules", type=int, default=4)
ap.add_argument("--module-size", type=float, default=0.005)
ap.add_argument("--out", default=os.path.join(here, "output"))
a = ap.parse_args()

L = a.module_size


def run(out, sets):
    if not os.path.exists(os.path.join(out, "summary.json")):
        cmd = [a.ldemfem, "--quiet", "--set", "Output directory=%s" % out,
               "--set", "Output/Plots=false"]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True)
    return json.load(open(os.path.join(out, "summary.json")))


print("| b [m] | model | sigma_p [MPa] | CV [%] | delta_c [um] | delta_u [um] | class by s "
      "| loop [s] | speed-up | FE cells | bridged nodes |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for b in a.sizes:
    n = round(b / L)
    models = [("full lattice", [])]
    for f in a.bands:
        h = round(f * n) * L
        models.append(("hybrid, band %.2g b" % f,
                       ["Coupling/Enabled=true", "Coupling/Lattice height=%.10g" % h,
                        "Coupling/Overlap width=%.10g" % (a.overlap_modules * L)]))
    full_loop = None
    for name, extra in models:
        runs = [run(os.path.join(a.out, "b%g" % b, name.replace(" ", "_").replace(",", ""),
                                 "seed%d" % s),
                    ["Random seed=%d" % s, "Specimen/Width=%g" % b, "Specimen/Height=%g" % b] + extra)
                for s in range(1, a.seeds + 1)]
        sp = [r["results"]["sigma_p"] for r in runs]
        loop = statistics.mean(r["loop_seconds"] for r in runs)
        full_loop = full_loop or loop
        cv = statistics.stdev(sp) / statistics.mean(sp) * 100 if len(sp) > 1 else float("nan")
        print("| %g | %s | %.3f | %.2f | %.1f | %.1f | %s | %.2f | %.2f | %d | %d |" % (
            b, name, statistics.mean(sp) / 1e6, cv,
            statistics.mean(r["results"]["delta_c"] for r in runs) * 1e6,
            statistics.mean(r["results"]["delta_u"] or float("nan") for r in runs) * 1e6,
            runs[0]["results"]["class_by_s"], loop, full_loop / loop,
            runs[0]["model"]["fe_cells"], runs[0]["model"]["bridged_nodes"]), flush=True)
