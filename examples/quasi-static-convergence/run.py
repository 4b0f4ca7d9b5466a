#!/usr/bin/env python3
"""Quasi-static convergence study (issue 3, item 6).

Runs the granite of Table 6 at several displacement rates and damping ratios,
4 realizations each, and prints the mean peak stress and displacement at the
peak, with the change when the rate is halved.  The defaults of ldemfem are the
rate and damping at which halving the rate changes sigma_p by less than 1 % and
delta_c by less than 3 %.

    python3 run.py [path/to/ldemfem] [--sizes 0.05 0.1] [--rates ...] [--damping ...]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("ldemfem", nargs="?", default=os.path.join(here, "../../build/bin/ldemfem"))
ap.add_argument("--sizes", type=float, nargs="+", default=[0.05, 0.1])
ap.add_argument("--rates", type=float, nargs="+", default=[0.2, 0.1, 0.05, 0.025, 0.0125])
ap.add_argument("--damping", type=float, nargs="+", default=[0.05])
ap.add_argument("--seeds", type=int, default=4)
ap.add_argument("--out", default=os.path.join(here, "output"))
ap.add_argument("--set", action="append", default=[], help="extra --set for every run")
a = ap.parse_args()

rows = []
for b in a.sizes:
    for xi in a.damping:
        prev = None
        for rate in sorted(a.rates, reverse=True):
            sp, dc, ke, wall = [], [], [], 0.0
            for seed in range(1, a.seeds + 1):
                out = os.path.join(a.out, "b%g_xi%g_v%g_s%d" % (b, xi, rate, seed))
                if not os.path.exists(os.path.join(out, "summary.json")):
                    cmd = [a.ldemfem, "--quiet",
                           "--set", "Output directory=%s" % out,
                           "--set", "Random seed=%d" % seed,
                           "--set", "Specimen/Width=%g" % b,
                           "--set", "Specimen/Height=%g" % b,
                           "--set", "Loading/Displacement rate=%g" % rate,
                           "--set", "Time integration/Damping ratio=%g" % xi]
                    for s in a.set:
                        cmd += ["--set", s]
                    t0 = time.time()
                    subprocess.run(cmd, check=True)
                    wall += time.time() - t0
                r = json.load(open(os.path.join(out, "summary.json")))["results"]
                sp.append(r["sigma_p"])
                dc.append(r["delta_c"])
                ke.append(r["max_kinetic_over_elastic_before_peak"])
            m_sp, m_dc = statistics.mean(sp), statistics.mean(dc)
            d_sp = d_dc = float("nan")
            if prev:
                d_sp = (m_sp / prev[0] - 1) * 100
                d_dc = (m_dc / prev[1] - 1) * 100
            rows.append((b, xi, rate, m_sp / 1e6, m_dc * 1e6, d_sp, d_dc, max(ke), wall))
            prev = (m_sp, m_dc)
            print("b %-5g xi %-5g rate %-7g m/s  sigma_p %7.3f MPa  delta_c %6.2f um  "
                  "halving: %+6.2f %% %+6.2f %%  max K/U %.3g  (%.0f s)" % rows[-1], flush=True)

print("\n| b [m] | damping ratio | rate [m/s] | mean sigma_p [MPa] | mean delta_c [um] "
      "| change of sigma_p on halving [%] | change of delta_c [%] | max K/U before peak |")
print("|---|---|---|---|---|---|---|---|")
for r in rows:
    print("| %g | %g | %g | %.3f | %.2f | %+.2f | %+.2f | %.3g |" % r[:8])
