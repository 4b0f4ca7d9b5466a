#!/usr/bin/env python3
"""Clamped against frictionless grips across the sizes of Table 7.

  clamped        the gripped faces are held in x too (Grips/Lateral restraint =
                 true, the default): the lateral contraction is stopped at the
                 faces, which makes stress concentrations at the four corners
  frictionless   the gripped nodes slide in x (Lateral restraint = false): a
                 uniform strain is then in equilibrium up to the grips

Both with the platen links (the default support). Prints, per size and grip,
the means over the seeds of sigma_p, delta_c, delta_u and where the final
crack is (mean height of the broken bars over the height: near 0 or 1 = at a
support), beside Table 7; every run in one script run, the runs of a size side
by side (--jobs).

    python3 run.py [path/to/ldemfem] [--sizes 0.05 0.2] [--seeds 4]
                   [--large-sizes 0.5 0.75 1.0] [--large-seeds 1] [--jobs 2]
"""
import argparse
import json
import os
import statistics
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "../../scripts"))
import ldemfem_vtu  # noqa: E402
import paper_tables  # noqa: E402
import run_pool  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("ldemfem", nargs="?", default=os.path.join(here, "../../build/bin/ldemfem"))
ap.add_argument("--sizes", type=float, nargs="*", default=[0.05, 0.2])
ap.add_argument("--seeds", type=int, default=4)
ap.add_argument("--large-sizes", type=float, nargs="*", default=[0.5, 0.75, 1.0])
ap.add_argument("--large-seeds", type=int, default=1)
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--out", default=os.path.join(here, "output"))
a = ap.parse_args()

grips = {"clamped": "true", "frictionless": "false"}
paper = paper_tables.read_table7()


def crack_height(directory):
    """Mean height of the broken bars of the last field, over the height."""
    pvd = os.path.join(directory, "fields.pvd")
    last = [d for d in ldemfem_vtu.read_pvd(pvd) if d[1] == 0][-1][2]
    grid = ldemfem_vtu.read_vtu(last)
    pts, ends, state = grid["points"], grid["connectivity"], grid["cell"]["state"]
    broken = ends[state == 2]
    if len(broken) == 0:
        return float("nan")
    y = 0.5 * (pts[broken[:, 0], 1] + pts[broken[:, 1], 1])
    return float(y.mean() / pts[:, 1].max())


runs = []
for b in a.sizes + a.large_sizes:
    seeds = a.seeds if b in a.sizes else a.large_seeds
    for seed in range(1, seeds + 1):
        for name, value in grips.items():
            d = os.path.join(a.out, f"b{b:g}", name, f"seed{seed}")
            runs.append((b, name, seed, d, [a.ldemfem, "--quiet",
                                            "--set", f"Specimen/Width={b}", "--set", f"Specimen/Height={b}",
                                            "--set", f"Random seed={seed}",
                                            "--set", f"Grips/Lateral restraint={value}",
                                            "--set", "Output/Plots=false",
                                            "--set", f"Output directory={d}"]))
seconds = run_pool.run_all([r[4] for r in runs], a.jobs)
print(f"{len(runs)} runs in {seconds:.0f} s ({a.jobs} at a time, one thread each)\n")

print("| b [m] | grips | seeds | sigma_p [MPa] (CV) | Table 7 | delta_c [um] | Table 7 | delta_u [um] | Table 7 | crack height / H |")
print("|---|---|---|---|---|---|---|---|---|---|")
for b in a.sizes + a.large_sizes:
    for name in grips:
        res = [json.load(open(os.path.join(r[3], "summary.json")))["results"] for r in runs if r[0] == b and r[1] == name]
        heights = [crack_height(r[3]) for r in runs if r[0] == b and r[1] == name]
        sp = [x["sigma_p"] / 1e6 for x in res]
        cv = 100 * statistics.stdev(sp) / statistics.mean(sp) if len(sp) > 1 else float("nan")
        p = paper.get(int(round(b * 1000)), {})
        print("| %g | %s | %d | %.2f%s | %s | %.1f | %s | %.1f | %s | %s |" % (
            b, name, len(res), statistics.mean(sp), " (%.1f %%)" % cv if len(sp) > 1 else "",
            p.get("sigma_p_MPa", "-"),
            statistics.mean(x["delta_c"] * 1e6 for x in res), p.get("delta_c_um", "-"),
            statistics.mean(x["delta_u"] * 1e6 for x in res), p.get("delta_u_um", "-"),
            ", ".join("%.2f" % h for h in heights)))
