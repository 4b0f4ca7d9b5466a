#!/usr/bin/env python3
"""How the lattice meets a glued platen (issue 3): three support treatments.

  face nodes    only the lattice nodes on the loaded faces move with the grips
                (Grips/Platen links = false, Held depth = 0)
  held row      also the first row of module centres, half a module inside, is
                held (Held depth = L/2; what the paper group's code does)
  platen links  face nodes held, and each end module centre is linked to the
                platen by a half centre link (Platen links = true; the default)

Prints, per size and treatment, the means over the seeds of sigma_p, delta_c,
delta_u, and where the final crack is (the height of the broken bars' mean
position, as a fraction of the height: 0 or 1 = at a support).

    python3 run.py [path/to/ldemfem] [--sizes 0.05 0.1 0.2] [--seeds 4]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "../../scripts"))
import paper_tables  # noqa: E402
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("ldemfem", nargs="?", default=os.path.join(here, "../../build/bin/ldemfem"))
ap.add_argument("--sizes", type=float, nargs="+", default=[0.05, 0.1, 0.2])
ap.add_argument("--seeds", type=int, default=4)
ap.add_argument("--out", default=os.path.join(here, "output"))
a = ap.parse_args()

treatments = {
    "face nodes": ["Grips/Platen links=false", "Grips/Held depth=0"],
    "held row": ["Grips/Platen links=false", "Grips/Held depth=0.0025"],
    "platen links": ["Grips/Platen links=true", "Grips/Held depth=0"],
}
paper = {b_mm / 1000: r for b_mm, r in paper_tables.read_table7().items()}

print("| b [m] | support | sigma_p [MPa] | delta_c [um] | delta_u [um] | crack height / H | paper sigma_p, delta_c, delta_u |")
print("|---|---|---|---|---|---|---|")
for b in a.sizes:
    for name, sets in treatments.items():
        sp, dc, du, crack = [], [], [], []
        for seed in range(1, a.seeds + 1):
            out = os.path.join(a.out, "b%g_%s_s%d" % (b, name.replace(" ", "-"), seed))
            if not os.path.exists(os.path.join(out, "summary.json")):
                cmd = [a.ldemfem, "--quiet", "--set", "Output directory=%s" % out,
                       "--set", "Random seed=%d" % seed,
                       "--set", "Specimen/Width=%g" % b, "--set", "Specimen/Height=%g" % b]
                for s in sets:
                    cmd += ["--set", s]
                subprocess.run(cmd, check=True)
            s = json.load(open(os.path.join(out, "summary.json")))
            r = s["results"]
            sp.append(r["sigma_p"])
            dc.append(r["delta_c"])
            du.append(r["delta_u"] if r["delta_u"] is not None else float("nan"))
            if "broken_bar_height_mean" in r:
                crack.append(r["broken_bar_height_mean"] / b)
        p = paper.get(b)
        ref = "%s, %s, %s" % (p["sigma_p_MPa"], p["delta_c_um"], p["delta_u_um"]) if p else ""
        c = "%.2f" % statistics.mean(crack) if crack else "-"
        print("| %g | %s | %.3f | %.1f | %.1f | %s | %s |" % (
            b, name, statistics.mean(sp) / 1e6, statistics.mean(dc) * 1e6,
            statistics.mean(du) * 1e6, c, ref), flush=True)
