#!/usr/bin/env bash
# The files a run writes for users (doc/outputs.md): the default 10x10x1
# granite specimen run to failure with a field every 20 um of grip
# displacement. The VTU files are read back (scripts/ldemfem_vtu.py, numpy)
# and checked against summary.json and curve.csv of the same run:
#  - fields.pvd lists every fields/lattice-NNNNNN.vtu, times increasing, the
#    last at the final time of curve.csv;
#  - each VTU has every node as a point and every bar as a VTK_LINE cell
#    (model nodes + platen nodes, bars + platen links), offsets 2, 4, ...;
#  - the final one has as many damaged (state 1) and broken (state 2) bars
#    as summary.json; damage is 0 for undamaged bars, 1 for broken ones and
#    strictly between for damaged ones; broken bars in tension carry no
#    force; the upper face moved in y by the grip displacement, the lower
#    not (both slide in x, frictionless, the middle node held);
#  - curve.png and damage.png are PNG files; with no usable python the run
#    prints one notice line and still succeeds; --quiet prints nothing.
#
# Usage: bash output_fields.sh <path-to-ldemfem> <scratch-dir>
scripts=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../scripts" && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

python=$(python_with numpy) # this test needs numpy too
[ -n "$python" ] || fail "no python3 with numpy to read the VTU files"

echo "check: a run with fields and plots"
"$ldemfem" --set "Output directory=run" --set "Output/Field interval=2e-5" >stdout.txt 2>stderr.txt \
  || fail "run failed (exit $?): $(cat stderr.txt)"
[ -s stderr.txt ] && fail "stderr not empty: $(cat stderr.txt)"

if [ -n "$python" ]; then
  PYTHONPATH=$scripts "$python" - <<'PY' || fail "field files do not match the run"
import csv, json, os, sys
import numpy as np
import ldemfem_vtu

bad = []
def check(ok, what):
    print(f"  {'ok  ' if ok else 'FAIL'} {what}")
    if not ok:
        bad.append(what)

summary = json.load(open("run/summary.json"))
model, results = summary["model"], summary["results"]
n_points = model["nodes"] + model["platen_nodes"]
n_cells = model["bars"] + model["platen_links"]
rows = list(csv.DictReader(open("run/curve.csv")))
final_time = float(rows[-1]["time"])

entries = ldemfem_vtu.read_pvd("run/fields.pvd")
files = sorted(f for f in os.listdir("run/fields") if f.endswith(".vtu"))
check(len(entries) == len(files) and len(entries) >= 5,
      f"fields.pvd lists {len(entries)} data sets, fields/ holds {len(files)} (>= 5 expected)")
check([os.path.basename(e[2]) for e in entries] == files, "the record lists the files in order")
times = [e[0] for e in entries]
check(all(a < b for a, b in zip(times, times[1:])), "times increase")
check(times[-1] == final_time, f"last time {times[-1]!r} = final time of curve.csv {final_time!r}")

for time, part, path in entries:
    g = ldemfem_vtu.read_vtu(path)
    ok = (g["n_points"] == n_points and g["n_cells"] == n_cells
          and g["points"].shape == (n_points, 3)
          and g["connectivity"].shape == (n_cells, 2)
          and np.all(g["types"] == 3)
          and np.array_equal(g["offsets"], 2 * np.arange(1, n_cells + 1))
          and g["connectivity"].min() >= 0 and g["connectivity"].max() < n_points
          and all(len(a) == n_cells for a in g["cell"].values())
          and g["point"]["displacement"].shape == (n_points, 3)
          and g["field"]["TimeValue"] == time)
    check(ok, f"{os.path.basename(path)}: {g['n_points']} points (expected {n_points}), "
              f"{g['n_cells']} line cells (expected {n_cells}), t = {time:.4g} s")

g = ldemfem_vtu.read_vtu(entries[-1][2])
state, damage = g["cell"]["state"], g["cell"]["damage"]
strain, force = g["cell"]["strain"], g["cell"]["force"]
counts = [int(np.count_nonzero(state == k)) for k in range(3)]
check(counts[1] == results["damaged_bars"] and counts[2] == results["broken_bars"]
      and sum(counts) == n_cells,
      f"final states {counts} (undamaged, damaged, broken); summary.json: "
      f"{results['damaged_bars']} damaged, {results['broken_bars']} broken")
check(counts[1] > 0 and counts[2] > 0, "a run to failure has damaged and broken bars")
check(np.all(damage[state == 0] == 0) and np.all(damage[state == 2] == 1)
      and np.all((damage[state == 1] > 0) & (damage[state == 1] < 1)),
      "damage 0 / (0, 1) / 1 for the three states")
tension_broken = (state == 2) & (strain > 0)
check(np.all(force[tension_broken] == 0), f"{int(tension_broken.sum())} broken bars in tension carry no force")
y = g["points"][:, 1]
u = g["point"]["displacement"]
top, bottom = y == y.max(), y == y.min()
grip = g["field"]["displacement"]
# The default platens are frictionless (doc/model.md §2b): the faces are held
# in y (and z, plane strain) and slide in x, the node nearest the middle of
# each face held in x.
x = g["points"][:, 0]
middle = bottom & (np.abs(x - 0.5 * (x.min() + x.max())) == np.abs(x[bottom] - 0.5 * (x.min() + x.max())).min())
check(np.allclose(u[top, 1], grip, rtol=1e-12, atol=0) and np.all(u[bottom][:, 1:] == 0),
      f"upper face moved in y by the grip displacement {grip * 1e6:.4g} um, lower face fixed in y and z")
check(np.all(u[middle, 0] == 0) and np.any(u[bottom, 0] != 0),
      "lower face slides in x (frictionless platen), its middle node held")
check(grip == float(rows[-1]["displacement"]), "field displacement = last displacement of curve.csv")
sys.exit(1 if bad else 0)
PY
fi

echo "check: VTK's own reader (what ParaView uses), where python3-vtk9 is installed"
vtk_python=$(python_with vtk)
if [ -n "$vtk_python" ]; then
  "$vtk_python" - <<'PY' || fail "VTK does not read the fields as written"
import json, sys, vtk
summary = json.load(open("run/summary.json"))
m = summary["model"]
reader = vtk.vtkXMLUnstructuredGridReader()
reader.SetFileName("run/fields/lattice-000009.vtu")
reader.Update()
g = reader.GetOutput()
states = g.GetCellData().GetArray("state")
broken = sum(1 for i in range(g.GetNumberOfCells()) if states.GetValue(i) == 2)
ok = (reader.GetErrorCode() == 0 and g.GetNumberOfPoints() == m["nodes"] + m["platen_nodes"]
      and g.GetNumberOfCells() == m["bars"] + m["platen_links"] and g.GetCellType(0) == 3
      and broken == summary["results"]["broken_bars"])
print(f"  {'ok  ' if ok else 'FAIL'} VTK reads {g.GetNumberOfPoints()} points, {g.GetNumberOfCells()} cells, {broken} broken")
sys.exit(0 if ok else 1)
PY
else
  echo "  skipped: no python3 with vtk"
fi

echo "check: plots"
for png in curve.png damage.png; do
  if [ "$(head -c 8 "run/$png" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; then
    echo "  ok   run/$png is a PNG file"
  else
    fail "run/$png missing or not a PNG (stdout: $(grep notice stdout.txt))"
  fi
done

echo "check: no usable python: one notice, success"
LDEMFEM_PYTHON=/nonexistent/python3 "$ldemfem" --set "Output directory=nopython" --set "Loading/Final displacement=5e-6" \
  --set "Output/Field interval=1" >stdout.txt 2>stderr.txt || fail "run failed without python"
n_notice=$(grep -c "^ldemfem: notice: no plot_run.py plots" stdout.txt)
echo "  $(grep notice stdout.txt)"
[ "$n_notice" -eq 1 ] || fail "$n_notice notice lines"
[ -f nopython/summary.json ] && [ -f nopython/fields.pvd ] || fail "files missing without python"
[ ! -e nopython/curve.png ] || fail "curve.png without python?"

echo "check: --quiet prints nothing"
"$ldemfem" --quiet --set "Output directory=quiet" --set "Output/Field interval=1" --set "Loading/Final displacement=5e-6" >stdout.txt 2>stderr.txt \
  || fail "quiet run failed"
[ -s stdout.txt ] && fail "--quiet printed: $(head -2 stdout.txt)"
[ -s stderr.txt ] && fail "--quiet wrote to stderr"
[ "$(ls quiet/fields | wc -l)" -eq 1 ] || fail "Field interval beyond failure: expected the final state only"

if [ "$failures" -ne 0 ]; then
  echo "output_fields: $failures failure(s)"
  exit 1
fi
echo "output_fields: all checks passed"
