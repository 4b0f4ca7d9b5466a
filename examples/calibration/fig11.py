#!/usr/bin/env python3
"""Fig. 11 of the paper, computed: s / s_LDEM against d_eq / L.

The granite of Table 6 (E 75 GPa, mu(G_f) 1300 N/m, L = 5 mm) on a square
b = 0.1 m specimen (20 x 20 x 1 modules, both faces clamped, constant loading
rate, the defaults of the code otherwise),
for CV(G_f) = 0.2, 0.4, 0.6 and d_eq / L from 1.5 (just above the lattice's
minimum 22/15) to 300, d_eq varied at fixed L. Each point is a study of
--seeds realizations (Study/Realizations, seeds 1..N) in
OUT/cv<CV>/dL<d_eq/L>/; a study resumes where it stopped, so the script can
be run again after an interruption and reuses every finished run.

For every point: s = sqrt(G_f E) / (mean sigma_p sqrt(b)) (Eq. 1),
s_LDEM = sqrt(d_eq / b) (Eq. 14), and their ratio, which equals
sqrt(G_f E / d_eq) / sigma_p: the bar's first-damage stress E eps_p over the
specimen's peak. Its scatter over seeds is the standard deviation of the
per-seed ratios. Writes fig11.csv and fig11.png beside this script (or
--csv, --png).

    python3 fig11.py [path/to/ldemfem] [--seeds 4] [--jobs 1] [--out DIR]
                     [--ratios 1.5 2 3 ...] [--cvs 0.2 0.4 0.6] [--plot-only]

The plot needs a python3 with matplotlib (/usr/bin/python3 has it).
"""
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "../../scripts"))
import run_pool  # noqa: E402

E, GF, L, B = 75e9, 1300.0, 0.005, 0.1
RATIOS = [1.5, 2, 3, 5, 10, 20, 30, 50, 100, 150, 200, 300]
CVS = [0.2, 0.4, 0.6]

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("ldemfem", nargs="?", default=os.path.join(here, "../../build/bin/ldemfem"))
ap.add_argument("--seeds", type=int, default=4)
ap.add_argument("--jobs", type=int, default=1, help="studies side by side")
ap.add_argument("--out", default=os.path.join(here, "output", "fig11"))
ap.add_argument("--ratios", type=float, nargs="+", default=RATIOS)
ap.add_argument("--cvs", type=float, nargs="+", default=CVS)
ap.add_argument("--csv", default=os.path.join(here, "fig11.csv"))
ap.add_argument("--png", default=os.path.join(here, "fig11.png"))
ap.add_argument("--plot-only", action="store_true", help="plot the CSV, run nothing")
args = ap.parse_args()


def study_dir(cv, ratio):
    return os.path.join(args.out, f"cv{cv:g}", f"dL{ratio:g}")


def command(cv, ratio):
    return [args.ldemfem, "--quiet",
            "--set", f"Output directory={study_dir(cv, ratio)}",
            "--set", f"Specimen/Width={B:g}", "--set", f"Specimen/Height={B:g}",
            "--set", f"Lattice/Module size={L:g}",
            "--set", f"Material/Young's modulus={E:g}",
            "--set", f"Material/Mean fracture energy={GF:g}",
            "--set", f"Material/Fracture energy CV={cv:g}",
            "--set", f"Material/Characteristic length={ratio * L:.10g}",
            "--set", f"Study/Realizations={args.seeds}",
            # clamped faces and a constant rate: the defaults when fig11.csv
            # was computed, written out since they changed
            "--set", "Grips/Lateral restraint=true",
            "--set", "Loading/Control=constant rate",
            "--set", "Output/Plots=false",
            # only the final state as fields: the runs are many
            "--set", "Output/Field interval=1"]


def point(cv, ratio):
    """The row of fig11.csv of one finished study."""
    d_eq = ratio * L
    sigma = []
    for seed in range(1, args.seeds + 1):
        with open(os.path.join(study_dir(cv, ratio), f"b{B:g}", f"seed{seed}", "summary.json")) as f:
            sigma.append(json.load(f)["results"]["sigma_p"])
    mean = statistics.mean(sigma)
    s = math.sqrt(GF * E) / (mean * math.sqrt(B))
    s_ldem = math.sqrt(d_eq / B)
    per_seed = [math.sqrt(GF * E) / (x * math.sqrt(B)) / s_ldem for x in sigma]
    return {"cv": cv, "d_eq_over_L": ratio, "d_eq": d_eq, "seeds": args.seeds,
            "sigma_p_mean": mean,
            "sigma_p_cv": statistics.stdev(sigma) / mean if len(sigma) > 1 else 0.0,
            "s": s, "s_ldem": s_ldem, "s_over_s_ldem": s / s_ldem,
            "s_over_s_ldem_sd": statistics.stdev(per_seed) if len(per_seed) > 1 else 0.0}


def plot(rows):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        if sys.executable != "/usr/bin/python3" and os.path.exists("/usr/bin/python3"):
            subprocess.run(["/usr/bin/python3", __file__, "--plot-only", "--csv", args.csv, "--png", args.png],
                           check=True)
            return
        print("fig11.py: no matplotlib, no plot")
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for cv in sorted({r["cv"] for r in rows}):
        pts = sorted((r for r in rows if r["cv"] == cv), key=lambda r: r["d_eq_over_L"])
        ax.errorbar([r["d_eq_over_L"] for r in pts], [r["s_over_s_ldem"] for r in pts],
                    yerr=[r["s_over_s_ldem_sd"] for r in pts], marker="o", ms=4, capsize=2,
                    label=f"CV = {cv:g}")
    ax.axvline(100, color="0.5", ls=":", lw=1,
               label="paper's reading: independent of $d_{eq}/L$ above about 100")
    ax.set_xscale("log")
    ax.set_xlabel("$d_{eq} / L$")
    ax.set_ylabel("$s / s_{LDEM}$")
    ax.set_title("Fig. 11 computed: granite, b = 0.1 m, L = 5 mm (bars: sd over seeds)", fontsize=9)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.png, dpi=130)
    print(f"fig11.py: {args.png} written")


def read_csv():
    with open(args.csv) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


if args.plot_only:
    plot(read_csv())
    sys.exit(0)

points = [(cv, ratio) for cv in args.cvs for ratio in args.ratios]
todo = []
for cv, ratio in points:
    done = all(os.path.exists(os.path.join(study_dir(cv, ratio), f"b{B:g}", f"seed{k}", "summary.json"))
               for k in range(1, args.seeds + 1))
    if not done:
        todo.append(command(cv, ratio))
print(f"fig11.py: {len(points)} points, {len(todo)} to run ({args.seeds} seeds each)")
if todo:
    print(f"fig11.py: ran in {run_pool.run_all(todo, args.jobs):.0f} s")
rows = [point(cv, ratio) for cv, ratio in points]
columns = list(rows[0])
with open(args.csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=columns, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
print(f"fig11.py: {args.csv} written")
for r in rows:
    print(f"  CV {r['cv']:g}  d_eq/L {r['d_eq_over_L']:>5g}  sigma_p {r['sigma_p_mean'] / 1e6:7.2f} MPa"
          f"  s/s_LDEM {r['s_over_s_ldem']:.3f} (sd {r['s_over_s_ldem_sd']:.3f})")
plot(rows)
