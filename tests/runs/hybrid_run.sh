#!/usr/bin/env bash
# Hybrid runs (Coupling/Enabled: lattice band of half the height, FE above
# and below, overlaps of 2 modules) of the b = 0.1 m granite specimen, to
# complete failure, with the default 2D plane-strain far field and with the
# 3D one (Coupling/Far field dimension = 3). Expected, for each: the model
# sizes of doc/hybrid.md (20 x 10 x 1 modules in the band, FE cells and
# bridged nodes present), the energy balance closed within 1 % of the
# external work (issue 4), the crack in the band (broken bars > 0, run ended
# by failure), a peak within 5 % of the full-lattice mean of Table 7 at
# b = 0.1 m (13.415 MPa; the peak is set in the band, which is the lattice of
# the full model), and the FE fields listed in fields.pvd. The 2D far field
# is the 3D one restricted to z-independent displacements (doc/hybrid.md
# section 2), so both give the same peak (within 0.5 %: the meshes differ
# away from the overlaps) with at most half the FE DOFs in 2D (here, with
# far fields of 8 modules, exactly half: 756 against 1512).
set -euo pipefail
ldemfem=$1
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"
for dim in 2 3; do
  "$ldemfem" --quiet --set "Output directory=$scratch/out$dim" \
    --set "Specimen/Width=0.1" --set "Specimen/Height=0.1" \
    --set "Coupling/Enabled=true" --set "Coupling/Lattice height=0.05" \
    --set "Coupling/Overlap width=0.01" --set "Coupling/Far field law=elastic" --set "Coupling/Far field dimension=$dim" \
    --set "Output/Plots=false"
done
python3 - "$scratch" <<'PY'
import json, sys
d = sys.argv[1]
peaks, dofs = {}, {}
for dim in (2, 3):
    out = "%s/out%d" % (d, dim)
    s = json.load(open(out + "/summary.json"))
    m, r = s["model"], s["results"]
    print("%dD model" % dim, {k: m[k] for k in ("nodes", "bars", "fe_cells", "fe_dofs", "bridged_nodes")})
    print("%dD sigma_p %.4g MPa, delta_c %.3g um, balance error %.2g of W"
          % (dim, r["sigma_p"] / 1e6, r["delta_c"] * 1e6, r["energy_balance_error"] / r["external_work"]))
    assert m["modules"] == [20, 10, 1], m["modules"]
    assert m["fe_cells"] > 0 and m["fe_dofs"] > 0 and m["bridged_nodes"] > 0
    assert r["failed"] is True and r["broken_bars"] > 0
    assert abs(r["energy_balance_error"]) < 0.01 * r["external_work"]
    assert abs(r["sigma_p"] / 13.415e6 - 1) < 0.05, r["sigma_p"]
    pvd = open(out + "/fields.pvd").read()
    assert "fe_lower" in pvd and "fe_upper" in pvd and "lattice-" in pvd
    peaks[dim], dofs[dim] = r["sigma_p"], m["fe_dofs"]
print("2D / 3D: sigma_p %.5f, FE DOFs %.3f" % (peaks[2] / peaks[3], dofs[2] / dofs[3]))
assert abs(peaks[2] / peaks[3] - 1) < 0.005
assert dofs[2] <= 0.5 * dofs[3]
print("hybrid run: OK")
PY
