#!/usr/bin/env python3
"""The hybrid with the far field's damage law against the full lattice
(issue 20; doc/hybrid.md section 10), on the series' own model:
prms/size-effect.prm (frictionless platens, quasi-static control), the
full-lattice runs taken from examples/size-effect-full/runs (the series),
the hybrids run here with the elastic and the calibrated far field.

    python3 examples/hybrid-vs-lattice/damage_law.py [path/to/ldemfem]
            [--sizes 0.5 1.0] [--seeds 1 2 3 4] [--bands 0.2 0.5]
            [--out hybrid-damage-output] [--threads 1] [--lattice]

Each hybrid is `ldemfem prms/size-effect.prm --set Coupling/Enabled=true
--set "Coupling/Lattice height=<band>" --set "Coupling/Overlap width=2 L"
--set "Coupling/Far field law=elastic|damage"` (the elastic far field
is no longer the default, doc/hybrid.md section 11); a finished run (summary.json) is
reused. With --lattice the full lattice is run here too (into <out>), so
that its loop time and the hybrids' are measured in one script run, one
after the other on the same machine. Prints a table per run and the means
per size and model (with the speed-up of the loop and per step against the
full lattice), and writes them to <out>/damage-law.md.
"""
import argparse
import json
import os
import statistics
import subprocess

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.normpath(os.path.join(here, "..", ".."))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("ldemfem", nargs="?", default=os.path.join(root, "build", "bin", "ldemfem"))
ap.add_argument("--sizes", type=float, nargs="+", default=[0.5, 1.0])
ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
ap.add_argument("--bands", type=float, nargs="+", default=[0.2, 0.5])
ap.add_argument("--out", default="hybrid-damage-output")
ap.add_argument("--threads", type=int, default=1)
ap.add_argument("--lattice", action="store_true", help="run the full lattice here instead of reading the series")
a = ap.parse_args()
L = 0.005
prm = os.path.join(root, "prms", "size-effect.prm")
series = os.path.join(root, "examples", "size-effect-full", "runs")


def load(directory):
    path = os.path.join(directory, "summary.json")
    return json.load(open(path)) if os.path.exists(path) else None


def run(out, sets):
    if load(out) is None:
        cmd = [a.ldemfem, prm, "--quiet", "--set", "Output directory=%s" % out,
               "--set", "Output/Plots=false", "--set", "Output/Checkpoint wall interval=0",
               "--set", "Study/Sizes=", "--set", "Study/Realizations=1"]
        for s in sets:
            cmd += ["--set", s]
        env = dict(os.environ, OMP_WAIT_POLICY="passive", OMP_NUM_THREADS=str(a.threads))
        subprocess.run(cmd, check=True, env=env)
    return load(out)


lines = ["| b [m] | model | seed | sigma_p [MPa] | delta_c [um] | delta_u [um] | delta_50/delta_c "
         "| class by s / curve | steps | loop [s] | per step [ms] |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
means = ["| b [m] | model | seeds | sigma_p [MPa] | vs lattice | delta_c [um] | vs lattice "
         "| delta_u [um] | vs lattice | classes | loop [s] | per step [ms] | speed-up loop / per step |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]


def row(b, name, seed, r):
    res = r["results"]
    return "| %g | %s | %d | %.3f | %.1f | %.1f | %.3f | %s / %s | %d | %.1f | %.3f |" % (
        b, name, seed, res["sigma_p"] / 1e6, res["delta_c"] * 1e6, (res["delta_u"] or float("nan")) * 1e6,
        res["delta_50_over_delta_c"] or float("nan"), res["class_by_s"], res["class_by_curve"], r["steps"],
        r["loop_seconds"], 1e3 * r["loop_seconds"] / r["steps"])


for b in a.sizes:
    n = round(b / L)
    lattice_sets = ["Specimen/Width=%.10g" % b, "Specimen/Height=%.10g" % b]
    models = [("full lattice", lattice_sets) if a.lattice else ("full lattice (series)", None)]
    for f in a.bands:
        h = round(f * n) * L
        base = ["Specimen/Width=%.10g" % b, "Specimen/Height=%.10g" % b, "Coupling/Enabled=true",
                "Coupling/Lattice height=%.10g" % h, "Coupling/Overlap width=%.10g" % (2 * L)]
        models.append(("hybrid %.2g b, elastic" % f, base + ["Coupling/Far field law=elastic"]))
        models.append(("hybrid %.2g b, damage" % f, base + ["Coupling/Far field law=damage"]))
    runs = {name: [] for name, _ in models}
    for seed in a.seeds:
        for name, sets in models:
            if sets is None:
                r = load(os.path.join(series, "b%g" % b, "seed%d" % seed))
                if r is None or "results" not in r:
                    raise SystemExit("no finished series run at b = %g m, seed %d" % (b, seed))
            else:
                tag = name.replace(" ", "_").replace(",", "")
                r = run(os.path.join(a.out, "b%g" % b, tag, "seed%d" % seed),
                        sets + ["Random seed=%d" % seed])
            runs[name].append(r)
            lines.append(row(b, name, seed, r))
            print(lines[-1], flush=True)
    ref = ref_loop = ref_step = None
    for name, _ in models:
        rs = runs[name]
        m = {k: statistics.mean(r["results"][k] or float("nan") for r in rs)
             for k in ("sigma_p", "delta_c", "delta_u")}
        ref = ref or m
        classes = sorted(set("%s/%s" % (r["results"]["class_by_s"], r["results"]["class_by_curve"]) for r in rs))
        step = statistics.mean(r["loop_seconds"] / r["steps"] for r in rs)
        loop = statistics.mean(r["loop_seconds"] for r in rs)
        ref_loop, ref_step = ref_loop or loop, ref_step or step
        means.append("| %g | %s | %d | %.3f | %+.1f %% | %.1f | %+.1f %% | %.1f | %+.1f %% | %s | %.1f | %.3f "
                     "| %.1f / %.1f |" % (
            b, name, len(rs), m["sigma_p"] / 1e6, 100 * (m["sigma_p"] / ref["sigma_p"] - 1),
            m["delta_c"] * 1e6, 100 * (m["delta_c"] / ref["delta_c"] - 1), m["delta_u"] * 1e6,
            100 * (m["delta_u"] / ref["delta_u"] - 1), ", ".join(classes), loop, 1e3 * step,
            ref_loop / loop, ref_step / step))
print()
print("\n".join(means))
os.makedirs(a.out, exist_ok=True)
with open(os.path.join(a.out, "damage-law.md"), "w") as f:
    f.write("\n".join(lines) + "\n\n" + "\n".join(means) + "\n")
