#!/usr/bin/env bash
# The hybrid (Coupling/Enabled) shared among MPI ranks (doc/hybrid.md, "MPI"):
# the b = 0.1 m specimen of hybrid_run.sh (lattice band of half the height,
# overlaps of 2 modules, 2D far field) run to complete failure on 1, 2 and
# 3 ranks. Expected:
# - the same model: fe_cells, fe_dofs, bridged_nodes, nodes and bars of
#   summary.json equal, mpi_ranks the number of ranks;
# - curve.csv: the same rows, time, displacement, damaged and broken bars
#   equal; stress and the five energies within 1e-9 of each column's
#   largest |value|; the same for the numbers of "results" in summary.json
#   (and its classes and failed flag equal). Why not equal: the far fields'
#   sums are added in partition order (doc/hybrid.md, "MPI"): a unit of
#   round-off per step in the FE forces, a few units of round-off of the
#   lattice's absolute positions, which the softening bars amplify while the
#   crack forms. Measured 3e-11 (stress) to 9e-11 (kinetic energy) of the
#   largest values; tests/mpi/hybrid_ranks_test.cc holds the run before any
#   bar breaks to 1e-10.
# - the FE fields written as one .pvtu per far field and output with one
#   .vtu piece per rank, the same fields.pvd records.
#
# Usage: bash hybrid_ranks.sh <path-to-ldemfem> <scratch-dir>
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

mpirun=(mpirun --allow-run-as-root --oversubscribe)
opts=(--quiet --set "Specimen/Width=0.1" --set "Specimen/Height=0.1"
  --set "Coupling/Enabled=true" --set "Coupling/Lattice height=0.05"
  --set "Coupling/Overlap width=0.01" --set "Coupling/Far field law=elastic" --set "Output/Plots=false")

for n in 1 2 3; do
  echo "check: the hybrid run to failure on $n rank(s)"
  "${mpirun[@]}" -np "$n" "$ldemfem" "${opts[@]}" --set "Output directory=np$n" \
    || fail "the run on $n ranks failed"
done

"$python" - <<'PY' || fail "the runs on 2 or 3 ranks differ from 1 rank"
import csv, json, os, sys
sys.path.insert(0, os.environ["support"])
import compare_runs

bound = 1e-9

def curve(d):
    rows = list(csv.reader(open(d + "/curve.csv")))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]

def summary(d):
    return json.load(open(d + "/summary.json"))

ok = True
def check(condition, message):
    global ok
    if not condition:
        print("  FAIL:", message)
        ok = False

header, one = curve("np1")
s1 = summary("np1")
model_keys = ("nodes", "bars", "fe_cells", "fe_dofs", "bridged_nodes")
print("  1 rank: %d rows, %d steps, sigma_p %.6g Pa, model %s"
      % (len(one), s1["steps"], s1["results"]["sigma_p"],
         {k: s1["model"][k] for k in model_keys}))
check(s1["results"]["failed"] is True, "the 1-rank run did not fail")
for n in (2, 3):
    d = "np%d" % n
    s = summary(d)
    check(s["model"]["mpi_ranks"] == n, "%s: mpi_ranks %s" % (d, s["model"]["mpi_ranks"]))
    for k in model_keys:
        check(s["model"][k] == s1["model"][k], "%s: model.%s %s against %s"
              % (d, k, s["model"][k], s1["model"][k]))
    check(s["steps"] == s1["steps"], "%s: %d steps against %d" % (d, s["steps"], s1["steps"]))
    failures = []
    for line in compare_runs.compare("np1", d, bound, failures):
        print(line)
    for f in failures:
        check(False, f)
    pvd1 = open("np1/fields.pvd").read()
    check(open(d + "/fields.pvd").read() == pvd1, "%s: fields.pvd differs" % d)
    pieces = [f for f in os.listdir(d + "/fields") if f.startswith("fe_lower_0000.") and f.endswith(".vtu")]
    check(len(pieces) == n, "%s: %d pieces of fe_lower_0000.pvtu" % (d, len(pieces)))
sys.exit(0 if ok else 1)
PY

[ "$failures" = 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "hybrid on ranks: OK"
