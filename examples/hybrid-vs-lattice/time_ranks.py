#!/usr/bin/env python3
"""Per-step time of the b = 1 m hybrid (band 0.2 b, overlaps of 2 modules,
2D far field: the model of results-b1.0.md) on 1 and 2 MPI ranks.

Runs the simulator to `Loading/Final displacement` (a few hundred steps of
the loading ramp, elastic) with one thread per rank, R = 1 and 2 alternated
--repeats times, and prints per run and as medians: the loop time per step
and its parts from summary.json's hybrid_step_seconds (rank 0's wall time in
the lattice's step, the two far fields' steps, and the coupling: gathers,
multiplier solves, corrections; what is left is the reaction, the energies
of the curve rows and the loop's own work).

    python3 time_ranks.py [path/to/ldemfem] [--repeats 3] [--final 2.5e-6]
"""
import argparse
import json
import os
import statistics
import subprocess

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("ldemfem", nargs="?", default=os.path.join(here, "../../build/bin/ldemfem"))
ap.add_argument("--repeats", type=int, default=3)
ap.add_argument("--final", type=float, default=2.5e-6, help="Loading/Final displacement [m]")
ap.add_argument("--out", default="/tmp/hybrid-time-ranks")
a = ap.parse_args()

sets = ["Specimen/Width=1", "Specimen/Height=1", "Coupling/Enabled=true",
        "Coupling/Lattice height=0.2", "Coupling/Overlap width=0.01",
        "Coupling/Far field law=elastic",  # as measured (no longer the default)
        "Loading/Final displacement=%g" % a.final, "Output/Plots=false",
        "Output/Field interval=1"]
env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
rows = {1: [], 2: []}
print("| ranks | steps | per step [ms] | lattice [ms] | far fields [ms] | coupling [ms] |")
print("|---|---|---|---|---|---|")
for _ in range(a.repeats):
    for n in (1, 2):
        out = "%s/np%d" % (a.out, n)
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(n), a.ldemfem,
               "--quiet", "--set", "Output directory=" + out]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, env=env)
        s = json.load(open(out + "/summary.json"))
        k = 1e3 / s["steps"]
        t = s["hybrid_step_seconds"]
        r = (s["loop_seconds"] * k, t["lattice"] * k, t["far_fields"] * k, t["coupling"] * k)
        rows[n].append(r)
        print("| %d | %d | %.3f | %.3f | %.3f | %.3f |" % ((n, s["steps"]) + r), flush=True)
print()
print("| ranks | median per step [ms] | lattice | far fields | coupling | FE share (far fields + coupling) |")
print("|---|---|---|---|---|---|")
for n in (1, 2):
    m = [statistics.median(r[i] for r in rows[n]) for i in range(4)]
    print("| %d | %.3f | %.3f | %.3f | %.3f | %.0f %% |" % (n, m[0], m[1], m[2], m[3], 100 * (m[2] + m[3]) / m[0]))
m1 = statistics.median(r[0] for r in rows[1])
m2 = statistics.median(r[0] for r in rows[2])
print("\nspeed-up of 2 ranks: %.2f" % (m1 / m2))
