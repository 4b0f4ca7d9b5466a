#!/usr/bin/env bash
# The embedded default case (the paper's granite, b = 0.05 m, 10x10x1 modules,
# plane strain, clamped grips with platen links, run to complete failure).
# Expected numbers: Table 7 of the paper, first row (b = 50 mm: sigma_p
# 13.461 MPa with CV 1.1 %, delta_c 26 um with CV 7.4 %, s 3.26, s_LDEM 5.41);
# one realization must fall within 5 % of sigma_p (4.5 of the paper's standard
# deviations) and 20 % of delta_c (the issue's target). The energy balance must
# close within 1 % of the external work, the run must end by failure, and the
# curve must be ductile at this size (s > 1.5, delta_50/delta_c > 1.4).
set -euo pipefail
ldemfem=$1
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"
cd "$scratch"
"$ldemfem" --quiet
test -s ldemfem-output/parameters.prm
test -s ldemfem-output/curve.csv
python3 - <<'PY'
import csv, json, math
s = json.load(open("ldemfem-output/summary.json"))
r = s["results"]
print("sigma_p %.4g MPa, delta_c %.3g um, delta_u %.3g um, delta_50/delta_c %.3g, s %.3g, "
      "s_LDEM %.3g, balance error %.2g of W, K/U before peak %.3g"
      % (r["sigma_p"] / 1e6, r["delta_c"] * 1e6, r["delta_u"] * 1e6,
         r["delta_50_over_delta_c"], r["s"], r["s_ldem"],
         r["energy_balance_error"] / r["external_work"],
         r["max_kinetic_over_elastic_before_peak"]))
assert r["failed"] is True
assert abs(r["sigma_p"] / 13.461e6 - 1) < 0.05, r["sigma_p"]
assert abs(r["delta_c"] / 26e-6 - 1) < 0.20, r["delta_c"]
assert abs(r["energy_balance_error"]) < 0.01 * r["external_work"]
assert r["class_by_s"] == "ductile" and r["class_by_curve"] == "ductile"
assert abs(r["s_ldem"] - math.sqrt(1.465 / 0.05)) < 1e-12
assert abs(r["s"] - math.sqrt(1300 * 75e9) / (r["sigma_p"] * math.sqrt(0.05))) < 1e-12
rows = list(csv.DictReader(open("ldemfem-output/curve.csv")))
assert {"time", "displacement", "stress"} <= set(rows[0]), rows[0].keys()
peak = max(float(x["stress"]) for x in rows)
assert abs(peak - r["sigma_p"]) <= 1e-9 * peak
assert float(rows[-1]["stress"]) < 0.02 * peak
print("default run: OK")
PY
