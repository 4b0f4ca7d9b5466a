#!/usr/bin/env bash
# The hybrid with the far field's damage law (Coupling/Far field law =
# damage; doc/hybrid.md section 10): the b = 0.1 m specimen of hybrid_run.sh
# (band of half the height, overlaps of 2 modules, 2D far field),
# frictionless platens, the law calibrated on a square of 0.1 m. Expected:
# - far-field-law.csv and far-field-calibration.csv written, the curve
#   rising from (0, 0) to a damage in (0, 1) at its last point;
# - the calibration is the same on 1 and 2 MPI ranks, byte for byte, and
#   the two runs agree to round-off (compare_runs.py, 1e-9);
# - the energy balance closes to 1e-6 of the external work with the far
#   field's dissipation counted (summary.json's energy_balance_error);
# - the far field carries diffuse damage: delta_c above the elastic far
#   field's (same band, same seed);
# - the far fields' field files read back (ldemfem_vtu.read_far_field): whole
#   meshes with each cell's damage in [0, 1], damaged at the end;
# - the written curve read back (Coupling/Damage curve = far-field-law.csv)
#   gives the same curve.csv byte for byte;
# - a restart from the older of two checkpoints gives the same curve.csv
#   and results byte for byte;
# - a missing curve file and a calibration square under 8 modules are each
#   refused with one message naming the entry, before anything runs.
#
# Usage: bash hybrid_damage.sh <path-to-ldemfem> <scratch-dir>
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

mpirun=(mpirun --allow-run-as-root --oversubscribe)
opts=(--quiet --set "Specimen/Width=0.1" --set "Specimen/Height=0.1"
  --set "Grips/Lateral restraint=false"
  --set "Coupling/Enabled=true" --set "Coupling/Lattice height=0.05"
  --set "Coupling/Overlap width=0.01" --set "Output/Plots=false")
damage=(--set "Coupling/Far field law=damage" --set "Coupling/Calibration size=0.1")

echo "check: the damage law calibrated and run on 1 and 2 ranks"
for n in 1 2; do
  "${mpirun[@]}" -np "$n" "$ldemfem" "${opts[@]}" "${damage[@]}" \
    --set "Output/Checkpoint interval=2000" --set "Output directory=np$n" \
    || fail "the run on $n ranks failed"
done
for f in far-field-law.csv far-field-calibration.csv; do
  [ -f "np1/$f" ] || fail "no $f"
done
cmp -s np1/far-field-law.csv np2/far-field-law.csv || fail "the calibration differs on 2 ranks"
"$python" "$support/compare_runs.py" np1 np2 --bound 1e-9 || fail "1 and 2 ranks differ beyond round-off"

echo "check: the curve, the energy balance, and delta_c against the elastic far field"
"$ldemfem" "${opts[@]}" --set "Coupling/Far field law=elastic" --set "Output directory=elastic" || fail "the elastic run failed"
"$python" - np1 elastic <<'PY' || fail "curve, balance or delta_c"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/far-field-law.csv")))
k = [float(r["strain"]) for r in rows]
d = [float(r["damage"]) for r in rows]
ok = k[0] == 0 and d[0] == 0 and 0 < d[-1] < 1 and all(b >= a for a, b in zip(d, d[1:]))
r = json.load(open(sys.argv[1] + "/summary.json"))["results"]
e = json.load(open(sys.argv[2] + "/summary.json"))["results"]
print("  curve: %d points, d = %.3f at strain %.3e; balance error %.2e of W; "
      "delta_c %.1f um (elastic far field %.1f um); sigma_p %.3f / %.3f MPa"
      % (len(k), d[-1], k[-1], r["energy_balance_error"], r["delta_c"] * 1e6,
         e["delta_c"] * 1e6, r["sigma_p"] / 1e6, e["sigma_p"] / 1e6))
ok = ok and abs(r["energy_balance_error"]) < 1e-6 and r["delta_c"] > 1.1 * e["delta_c"]
sys.exit(0 if ok else 1)
PY

echo "check: the far field's cell damage read back from its field files (scripts/ldemfem_vtu.py)"
scripts=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../scripts" && pwd)
numpy_python=$(python_with numpy)
[ -n "$numpy_python" ] || fail "no python3 with numpy to read the field files"
PYTHONPATH=$scripts "$numpy_python" - np1 <<'PY' || fail "the far field's damage in its field files"
import sys
import numpy as np
import ldemfem_vtu
frames = ldemfem_vtu.read_pvd(sys.argv[1] + "/fields.pvd")
last = max(t for t, _, _ in frames)
parts = {p: f for t, p, f in frames if t == last}
ok = set(parts) == {0, 1, 2}
for p in (1, 2):
    fe = ldemfem_vtu.read_far_field(parts[p])
    q, d = fe["quads"], fe["cell"]["damage"]
    # A whole far field: cells spanning the width (points are Float32),
    # damage in [0, 1], damaged at the end of a run to failure; no cell of
    # zero area.
    area = 0.5 * np.abs(np.sum(q[:, :, 0] * np.roll(q[:, :, 1], -1, axis=1)
                               - np.roll(q[:, :, 0], -1, axis=1) * q[:, :, 1], axis=1))
    print("  far field %d: %d cells over x in [%.3f, %.3f], damage %.3f-%.3f"
          % (p, len(d), q[:, :, 0].min(), q[:, :, 0].max(), d.min(), d.max()))
    ok = ok and len(d) == len(q) > 0 and area.min() > 0
    ok = ok and abs(q[:, :, 0].min()) < 1e-8 and abs(q[:, :, 0].max() - 0.1) < 1e-8
    ok = ok and d.min() >= 0 and d.max() <= 1 and d.max() > 0
sys.exit(0 if ok else 1)
PY

echo "check: the written curve read back gives the same run"
"$ldemfem" "${opts[@]}" --set "Coupling/Far field law=damage" \
  --set "Coupling/Damage curve=np1/far-field-law.csv" \
  --set "Output/Checkpoint interval=2000" --set "Output directory=from-file" \
  || fail "the run from the curve file failed"
cmp -s np1/curve.csv from-file/curve.csv || fail "curve.csv differs with the curve read back"

echo "check: restart from the older checkpoint gives the same files"
restart_older np1 restart1
cmp -s np1/curve.csv restart1/curve.csv || fail "curve.csv differs after the restart"
same_results np1 restart1 || fail "results differ after the restart"

echo "check: bad input is refused with one message"
for bad in "Coupling/Damage curve=no-such-file.csv" "Coupling/Calibration size=0.02"; do
  "$ldemfem" "${opts[@]}" --set "Coupling/Far field law=damage" --set "$bad" \
    --set "Output directory=bad" 2>bad.txt && fail "'$bad' was accepted"
  echo "  $bad: $(cat bad.txt)"
  [ "$(grep -c . bad.txt)" -eq 1 ] || fail "'$bad': not one line"
  grep -q "${bad%%=*}" bad.txt || fail "'$bad': the message does not name the entry"
  [ -d bad ] && fail "'$bad': an output directory was made"
done

[ "$failures" = 0 ] || { echo "hybrid_damage: $failures failure(s)"; exit 1; }
echo "hybrid_damage: all checks passed"
