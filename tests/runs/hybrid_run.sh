#!/usr/bin/env bash
# A hybrid run (Coupling/Enabled: lattice band of half the height, FE above
# and below, overlaps of 2 modules) of the b = 0.1 m granite specimen, to
# complete failure. Expected: the model sizes of doc/hybrid.md (20 x 10 x 1
# modules in the band, FE cells and bridged nodes present), the energy balance
# closed within 1 % of the external work (issue 4), the crack in the band
# (broken bars > 0, run ended by failure), a peak within 5 % of the
# full-lattice mean of Table 7 at b = 0.1 m (13.415 MPa; the peak is set in
# the band, which is the lattice of the full model), and the FE fields listed
# in fields.pvd.
set -euo pipefail
ldemfem=$1
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"
"$ldemfem" --quiet --set "Output directory=$scratch/out" \
  --set "Specimen/Width=0.1" --set "Specimen/Height=0.1" \
  --set "Coupling/Enabled=true" --set "Coupling/Lattice height=0.05" \
  --set "Coupling/Overlap width=0.01" --set "Output/Plots=false"
python3 - "$scratch/out" <<'PY'
import json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
m, r = s["model"], s["results"]
print("model", {k: m[k] for k in ("nodes", "bars", "fe_cells", "fe_dofs", "bridged_nodes")})
print("sigma_p %.4g MPa, delta_c %.3g um, balance error %.2g of W"
      % (r["sigma_p"] / 1e6, r["delta_c"] * 1e6, r["energy_balance_error"] / r["external_work"]))
assert m["modules"] == [20, 10, 1], m["modules"]
assert m["fe_cells"] > 0 and m["fe_dofs"] > 0 and m["bridged_nodes"] > 0
assert r["failed"] is True and r["broken_bars"] > 0
assert abs(r["energy_balance_error"]) < 0.01 * r["external_work"]
assert abs(r["sigma_p"] / 13.415e6 - 1) < 0.05, r["sigma_p"]
pvd = open(d + "/fields.pvd").read()
assert "fe_lower" in pvd and "fe_upper" in pvd and "lattice-" in pvd
print("hybrid run: OK")
PY
