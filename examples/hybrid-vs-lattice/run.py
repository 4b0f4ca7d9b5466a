#!/usr/bin/env python3
"""Hybrid (lattice band + FE far field) against the full lattice, to failure.

For each size b and seed, runs the default granite specimen with the
simulator (ldemfem --set ...) as a full lattice and as hybrids with lattice
bands of the given fractions of the height (Coupling/Enabled, overlaps of
Coupling/Overlap width, Coupling/Far field dimension), seed by seed in turn
(full lattice, then each hybrid) so that a changing load on the machine hits
all models alike. With --held-depths also full lattices whose grips hold
the first part of the specimen (Grips/Held depth), a reference that fails in
the bulk like the hybrid, whose grips are continuum faces. Prints per run sigma_p, delta_c, delta_u, the class by s
and the loop wall time, then per model the mean and CV of sigma_p, mean and
standard deviation of delta_c, mean delta_u, the class, the mean loop time
and the speed-up against the full lattice (loop time and total wall time of
the runs), all measured in this one script run. Existing results are reused
unless --fresh (which deletes the output of the sizes asked for first).

    python3 run.py [path/to/ldemfem] [--sizes 0.2] [--seeds 4] [--bands 0.5 0.8]
                   [--overlap-modules 4] [--dimension 2] [--held-depths 0.0025]
                   [--grips false] [--grip-type rotating] [--field-interval 0]
                   [--fresh] [--out output]

--grips sets Grips/Lateral restraint (true: clamped faces, false:
frictionless platens, lower: the lower face clamped) and --grip-type
Grips/Type (fixed or rotating: hinged platens) for every model, the full
lattice's grips and the hybrid's FE faces alike; without them each run takes
the simulator's defaults.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("ldemfem", nargs="?", default=os.path.join(here, "../../build/bin/ldemfem"))
ap.add_argument("--sizes", type=float, nargs="+", default=[0.2])
ap.add_argument("--seeds", type=int, default=4)
ap.add_argument("--bands", type=float, nargs="+", default=[0.5, 0.8])
ap.add_argument("--overlap-modules", type=int, default=4)
ap.add_argument("--dimension", type=int, default=2, help="Coupling/Far field dimension")
ap.add_argument("--module-size", type=float, default=0.005)
ap.add_argument("--field-interval", type=float, default=0.0,
                help="Output/Field interval [m] of every run (0: the simulator's default)")
ap.add_argument("--held-depths", type=float, nargs="*", default=[],
                help="also run the full lattice with Grips/Held depth = each of these [m] (a reference "
                     "that fails in the bulk rather than in the grips' surface layer)")
ap.add_argument("--grips", choices=["true", "false", "lower"], default=None,
                help="Grips/Lateral restraint of every run (default: the simulator's)")
ap.add_argument("--grip-type", choices=["fixed", "rotating"], default=None,
                help="Grips/Type of every run (default: the simulator's)")
ap.add_argument("--fresh", action="store_true")
ap.add_argument("--out", default=os.path.join(here, "output"))
a = ap.parse_args()

L = a.module_size


def run(out, sets):
    if not os.path.exists(os.path.join(out, "summary.json")):
        cmd = [a.ldemfem, "--quiet", "--set", "Output directory=%s" % out,
               "--set", "Output/Plots=false"]
        if a.field_interval > 0:
            cmd += ["--set", "Output/Field interval=%.10g" % a.field_interval]
        if a.grips is not None:
            cmd += ["--set", "Grips/Lateral restraint=%s" % a.grips]
        if a.grip_type is not None:
            cmd += ["--set", "Grips/Type=%s" % a.grip_type]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, env=dict(os.environ, OMP_WAIT_POLICY="passive"))
    return json.load(open(os.path.join(out, "summary.json")))


summary = []
for b in a.sizes:
    n = round(b / L)
    size_dir = os.path.join(a.out, "b%g" % b)
    if a.fresh and os.path.isdir(size_dir):
        shutil.rmtree(size_dir)
    models = [("full lattice", [])]
    for d in a.held_depths:
        models.append(("full lattice, grips hold %g mm" % (d * 1e3), ["Grips/Held depth=%.10g" % d]))
    for f in a.bands:
        h = round(f * n) * L
        models.append(("hybrid, band %.2g b" % f,
                       ["Coupling/Enabled=true", "Coupling/Lattice height=%.10g" % h,
                        "Coupling/Overlap width=%.10g" % (a.overlap_modules * L),
                        "Coupling/Far field dimension=%d" % a.dimension,
                        # the far field of these results (no longer the default)
                        "Coupling/Far field law=elastic"]))
    runs = {name: [] for name, _ in models}
    print("| b [m] | model | seed | sigma_p [MPa] | delta_c [um] | delta_u [um] | class by s "
          "| steps | loop [s] | per step [ms] | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for s in range(1, a.seeds + 1):
        for name, extra in models:
            r = run(os.path.join(size_dir, name.replace(" ", "_").replace(",", ""), "seed%d" % s),
                    ["Random seed=%d" % s, "Specimen/Width=%g" % b, "Specimen/Height=%g" % b] + extra)
            runs[name].append(r)
            res = r["results"]
            print("| %g | %s | %d | %.3f | %.1f | %.1f | %s | %d | %.1f | %.3f | %.1f |" % (
                b, name, s, res["sigma_p"] / 1e6, res["delta_c"] * 1e6,
                (res["delta_u"] or float("nan")) * 1e6, res["class_by_s"], r["steps"],
                r["loop_seconds"], 1e3 * r["loop_seconds"] / r["steps"], r["wall_seconds"]), flush=True)
    print()
    print("| b [m] | model | sigma_p [MPa] | CV [%] | delta_c [um] | sd delta_c [um] | delta_u [um] "
          "| class by s | loop [s] | speed-up (loop) | speed-up (wall) | speed-up per step "
          "| FE cells | FE DOFs | bridged nodes |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    full_loop = full_wall = full_step = None
    for name, _ in models:
        rs = runs[name]
        sp = [r["results"]["sigma_p"] for r in rs]
        dc = [r["results"]["delta_c"] for r in rs]
        loop = statistics.mean(r["loop_seconds"] for r in rs)
        wall = statistics.mean(r["wall_seconds"] for r in rs)
        step = statistics.mean(r["loop_seconds"] / r["steps"] for r in rs)
        full_loop = full_loop or loop
        full_wall = full_wall or wall
        full_step = full_step or step
        cv = statistics.stdev(sp) / statistics.mean(sp) * 100 if len(sp) > 1 else float("nan")
        sd = statistics.stdev(dc) * 1e6 if len(dc) > 1 else float("nan")
        classes = sorted(set(r["results"]["class_by_s"] for r in rs))
        row = {"b": b, "model": name, "sigma_p": statistics.mean(sp), "cv": cv,
               "delta_c": statistics.mean(dc), "sd_delta_c": sd * 1e-6,
               "delta_u": statistics.mean(r["results"]["delta_u"] or float("nan") for r in rs),
               "classes": classes, "loop": loop, "wall": wall,
               "speed_up_loop": full_loop / loop, "speed_up_wall": full_wall / wall,
               "speed_up_step": full_step / step}
        summary.append(row)
        print("| %g | %s | %.3f | %.2f | %.1f | %.1f | %.1f | %s | %.1f | %.2f | %.2f | %.2f | %d | %d | %d |" % (
            b, name, row["sigma_p"] / 1e6, cv, row["delta_c"] * 1e6, sd, row["delta_u"] * 1e6,
            "/".join(classes), loop, row["speed_up_loop"], row["speed_up_wall"], row["speed_up_step"],
            rs[0]["model"]["fe_cells"], rs[0]["model"]["fe_dofs"], rs[0]["model"]["bridged_nodes"]),
            flush=True)
    print()
os.makedirs(a.out, exist_ok=True)
json.dump(summary, open(os.path.join(a.out, "summary-%s.json" % "-".join("%g" % b for b in a.sizes)), "w"),
          indent=1)
