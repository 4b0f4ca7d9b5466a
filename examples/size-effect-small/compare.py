#!/usr/bin/env python3
"""Compare the runs of run.sh with Table 7 of the paper.

    python3 compare.py OUTPUT_DIR VARIANT [VARIANT ...]

Reads OUTPUT_DIR/VARIANT/bNNN-seedS/{summary.json,curve.csv}, prints per
variant a table beside Table 7 (data/paper/table7_ldem_granite.csv): the means
over the realizations of sigma_p, delta_c, delta_u, delta_50 (the paper's
delta_sol column) with their CVs (sample standard deviation / mean), the mean
s of Eq. 1 and s_LDEM of Eq. 14, the paper's values and the relative
differences; then the checks of issue 3 (mean sigma_p within 5 % of
13.4 MPa, its CV below 3 %, delta_c within 20 % of Table 7), the run
diagnostics, and writes OUTPUT_DIR/curves.png (stress-displacement curves of
all runs, coloured by size, one panel per variant). Standard library and
matplotlib only.
"""
import csv
import glob
import json
import math
import os
import re
import statistics
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "../../scripts"))
import paper_tables  # noqa: E402

held_depth_of = {"held-0": "0", "held-half": "0.0025"}


def read_table7():
    return {b: {k: float(v) for k, v in r.items()} for b, r in paper_tables.read_table7().items()}


def read_runs(directory):
    """Runs of one variant, grouped by b [mm]: list of dicts."""
    runs = {}
    for summary_path in sorted(glob.glob(os.path.join(directory, "b*-seed*/summary.json"))):
        run_dir = os.path.dirname(summary_path)
        m = re.match(r"b(\d+)-seed(\d+)$", os.path.basename(run_dir))
        with open(summary_path) as f:
            summary = json.load(f)
        u, s = [], []
        with open(os.path.join(run_dir, "curve.csv")) as f:
            for row in csv.DictReader(f):
                u.append(float(row["displacement"]))
                s.append(float(row["stress"]))
        runs.setdefault(int(m.group(1)), []).append(
            {"seed": int(m.group(2)), "summary": summary, "u": u, "stress": s})
    return runs


def number(x):
    return float("nan") if x is None else float(x)


def mean_cv(values):
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return float("nan"), float("nan")
    m = statistics.mean(values)
    cv = statistics.stdev(values) / m if len(values) > 1 else float("nan")
    return m, cv


def diff(ours, paper):
    return "%+.1f %%" % (100 * (ours / paper - 1)) if math.isfinite(ours) else "-"


def report(variant, runs, table7):
    print("\n## Support %s (Grips/Held depth = %s m)\n" % (variant, held_depth_of.get(variant, "?")))
    print("| b [m] | source | sigma_p [MPa] | CV [%] | delta_c [um] | CV [%] | delta_u [um] "
          "| CV [%] | delta_50 [um] | s | s_LDEM |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    checks, diagnostics = [], []
    for b_mm in sorted(runs):
        group = runs[b_mm]
        res = [r["summary"]["results"] for r in group]
        sp, sp_cv = mean_cv([number(r["sigma_p"]) * 1e-6 for r in res])
        dc, dc_cv = mean_cv([number(r["delta_c"]) * 1e6 for r in res])
        du, du_cv = mean_cv([number(r["delta_u"]) * 1e6 for r in res])
        d50, _ = mean_cv([number(r["delta_50"]) * 1e6 for r in res])
        s, _ = mean_cv([number(r["s"]) for r in res])
        sl, _ = mean_cv([number(r["s_ldem"]) for r in res])
        p = table7[b_mm]
        b = b_mm / 1000
        print("| %.2f | ldemfem (%d runs) | %.3f | %.2f | %.1f | %.2f | %.1f | %.2f | %.1f | %.2f | %.2f |"
              % (b, len(group), sp, 100 * sp_cv, dc, 100 * dc_cv, du, 100 * du_cv, d50, s, sl))
        print("| %.2f | Table 7 | %.3f | %.2f | %.0f | %.2f | %.0f | %.2f | %.0f | %.2f | %.2f |"
              % (b, p["sigma_p_MPa"], p["sigma_p_CV_pct"], p["delta_c_um"], p["delta_c_CV_pct"],
                 p["delta_u_um"], p["delta_u_CV_pct"], p["delta_sol_um"], p["s_printed"],
                 p["s_ldem_printed"]))
        print("| %.2f | difference | %s | | %s | | %s | | %s | %s | %s |"
              % (b, diff(sp, p["sigma_p_MPa"]), diff(dc, p["delta_c_um"]), diff(du, p["delta_u_um"]),
                 diff(d50, p["delta_sol_um"]), diff(s, p["s_printed"]), diff(sl, p["s_ldem_printed"])))
        checks.append((b, abs(sp / 13.4 - 1) < 0.05, sp / 13.4 - 1, 100 * sp_cv < 3, 100 * sp_cv,
                       abs(dc / p["delta_c_um"] - 1) < 0.2, dc / p["delta_c_um"] - 1))
        summaries = [r["summary"] for r in group]
        diagnostics.append((
            b, group[0]["summary"]["model"]["modules"],
            statistics.mean(number(r["broken_bars"]) for r in res),
            max(abs(number(r["energy_balance_error"])) / number(r["external_work"]) for r in res),
            max(number(r["max_kinetic_over_elastic_before_peak"]) for r in res),
            statistics.mean(x["fracture_energy_realised"]["mean"] for x in summaries),
            statistics.mean(x["fracture_energy_realised"]["cv"] for x in summaries),
            statistics.mean(x["steps"] for x in summaries),
            statistics.mean(x["wall_seconds"] for x in summaries),
            summaries[0]["displacement_rate"]))
    print("\ndelta_50 is compared with the paper's delta_sol column; s is the mean over the runs of "
          "Eq. 1 with R = b; differences are (ours / paper - 1).\n")
    print("Checks of issue 3:")
    for b, ok_sp, d_sp, ok_cv, cv, ok_dc, d_dc in checks:
        print("  b = %.2f m: mean sigma_p vs 13.4 MPa %+.1f %% (%s), CV %.2f %% (%s), "
              "delta_c vs Table 7 %+.1f %% (%s)"
              % (b, 100 * d_sp, "within 5 %" if ok_sp else "MISSES 5 %", cv,
                 "below 3 %" if ok_cv else "NOT below 3 %", 100 * d_dc,
                 "within 20 %" if ok_dc else "MISSES 20 %"))
    print("\n| b [m] | modules | broken bars (mean) | max abs(energy error)/W | max K/U before peak "
          "| realised G_f mean [N/m] | realised G_f CV | steps (mean) | wall s per run | rate [m/s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for d in diagnostics:
        print("| %.2f | %s | %.0f | %.1e | %.3f | %.1f | %.3f | %.0f | %.2f | %.3g |"
              % (d[0], "x".join(str(n) for n in d[1]), *d[2:]))
    print("\nPer run:\n")
    print("| b [m] | seed | sigma_p [MPa] | delta_c [um] | delta_50 [um] | delta_u [um] | broken | failed |")
    print("|---|---|---|---|---|---|---|---|")
    for b_mm in sorted(runs):
        for r in sorted(runs[b_mm], key=lambda r: r["seed"]):
            x = r["summary"]["results"]
            print("| %.2f | %d | %.3f | %.1f | %.1f | %.1f | %d | %s |"
                  % (b_mm / 1000, r["seed"], number(x["sigma_p"]) * 1e-6, number(x["delta_c"]) * 1e6,
                     number(x["delta_50"]) * 1e6, number(x["delta_u"]) * 1e6, x["broken_bars"],
                     x.get("failed", "?")))


def plot(output_dir, all_runs, table7):
    try:
        import matplotlib
    except ImportError:
        sys.exit("compare.py: matplotlib is missing for %s; the tables are above, no figure "
                 "(Debian: python3-matplotlib, for /usr/bin/python3)" % sys.executable)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(all_runs), figsize=(6 * len(all_runs), 4.5), sharey=True,
                             squeeze=False)
    colours = {50: "tab:blue", 100: "tab:orange", 200: "tab:green"}
    for ax, (variant, runs) in zip(axes[0], all_runs.items()):
        for b_mm in sorted(runs):
            c = colours.get(b_mm, "k")
            for i, r in enumerate(runs[b_mm]):
                ax.plot([x * 1e6 for x in r["u"]], [x * 1e-6 for x in r["stress"]], color=c, lw=0.8,
                        label="b = %.2f m" % (b_mm / 1000) if i == 0 else None)
            p = table7[b_mm]
            ax.plot(p["delta_c_um"], p["sigma_p_MPa"], "x", color=c, ms=9, mew=2,
                    label="Table 7 (delta_c, sigma_p), b = %.2f m" % (b_mm / 1000))
        ax.set_title("Grips/Held depth = %s m" % held_depth_of.get(variant, variant))
        ax.set_xlabel("displacement of the upper face [um]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("stress at the lower support [MPa]")
    fig.suptitle("Granite (Table 6), 4 realizations per size")
    fig.tight_layout()
    path = os.path.join(output_dir, "curves.png")
    fig.savefig(path, dpi=130)
    print("\nwrote %s" % path)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    output_dir, variants = sys.argv[1], sys.argv[2:]
    table7 = read_table7()
    all_runs = {}
    for variant in variants:
        runs = read_runs(os.path.join(output_dir, variant))
        if not runs:
            sys.exit("compare.py: no runs under %s" % os.path.join(output_dir, variant))
        all_runs[variant] = runs
        report(variant, runs, table7)
    plot(output_dir, all_runs, table7)


if __name__ == "__main__":
    main()
