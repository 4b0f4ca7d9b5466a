#!/usr/bin/env python3
"""The bounds of s of every grip variant in one table and one figure.

    python3 examples/grip-influence/bounds.py

Reads runs/restraint/ and runs/rotating/ (run.sh: their bounds.csv and each
variant's study.csv); writes bounds.md (per variant: s_ductile and s_brittle
with their standard deviation over the seeds, and the mean peak stress at each
size) and bounds.png (scripts/plot_bounds.py's two figures side by side).
"""
import math
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
import plot_bounds  # noqa: E402

LABELS = {"true": "clamped faces", "false": "frictionless platens",
          "lower": "lower face clamped", "rotating": "rotating platens"}

variants = []
for study in ("restraint", "rotating"):
    if os.path.exists(os.path.join(here, "runs", study, "bounds.csv")):
        variants += plot_bounds.read_variants(os.path.join(here, "runs", study), LABELS)
if not variants:
    sys.exit("bounds.py: no bounds.csv yet (run run.sh)")


def cell(row, key):
    v, sd = float(row[key]), float(row[key + "_sd"])
    if math.isnan(v):
        return "-"
    return f"{v:.2f}" + ("" if math.isnan(sd) else f" +- {sd:.2f}")


sizes = [r["b"] for r in variants[0][2]]
lines = ["| variant | s_ductile (1.4) | s_brittle (1.05) | seeds crossing | "
         + " | ".join(f"sigma_p {float(b):g} m [MPa]" for b in sizes) + " |",
         "|---|---|---|---|" + "---|" * len(sizes)]
for label, row, study in variants:
    peaks = {r["b"]: float(r["sigma_p_mean"]) / 1e6 for r in study}
    lines.append(f"| {label} | {cell(row, 's_ductile')} | {cell(row, 's_brittle')} | "
                 f"{row['seeds_ductile']}, {row['seeds_brittle']} | "
                 + " | ".join(f"{peaks[b]:.2f}" if b in peaks else "-" for b in sizes) + " |")
with open(os.path.join(here, "bounds.md"), "w") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))

fig, (left, right) = plot_bounds.plt.subplots(1, 2, figsize=(11, 4.4))
plot_bounds.draw_bounds(left, variants)
plot_bounds.draw_variants(right, variants)
right.legend(fontsize=6, loc="upper left")
fig.tight_layout()
fig.savefig(os.path.join(here, "bounds.png"), dpi=120)
