#!/usr/bin/env bash
# Dry runs of the default specimen (10x10x1 modules) and of the paper's largest
# (700x700x1): summary.json must hold the model sizes of doc/model.md §1
# (342 nodes = 1026 DOF and 1541 bars; 1,472,802 nodes = 4,418,406 DOF and
# 7,352,801 bars), a positive time step and the resident memory; the memory
# estimate made before the model is built (core/memory_estimate.h) within 5 %
# of the resident memory after the set-up (doc/performance.md, "Memory
# held": 3 % below at 700x700x1); and a model that cannot fit (b = 50 m,
# 1.5e9 bars, about 140 GiB) refused at once in one line naming its need and
# the memory available, with no output directory made.
set -euo pipefail
ldemfem=$1
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"

check() {
  python3 - "$1" "$2" "$3" "$4" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m = s["model"]
want = dict(nodes=int(sys.argv[2]), dofs=int(sys.argv[3]), bars=int(sys.argv[4]))
bad = [k for k in want if m[k] != want[k]]
print("%s: nodes %d dofs %d bars %d, time step %.4g s, resident %.0f MiB, set-up %.2f s"
      % (sys.argv[1], m["nodes"], m["dofs"], m["bars"], s["time_step"],
         m["resident_bytes_after_setup"] / 2**20, s["setup_seconds"]))
assert not bad, "wrong %s: %s vs %s" % (bad, [m[k] for k in bad], [want[k] for k in bad])
assert s["time_step"] > 0 and m["resident_bytes_after_setup"] > 0
assert "results" not in s, "a dry run must not write results"
ratio = m["estimated_bytes_after_setup"] / m["resident_bytes_after_setup"]
print("  memory estimate %.0f MiB = %.3f of the resident" % (m["estimated_bytes_after_setup"] / 2**20, ratio))
assert abs(ratio - 1) < 0.05, "memory estimate off by more than 5 %%: %.3f" % ratio
PY
}

"$ldemfem" --dry-run --quiet --set "Output directory=$scratch/small"
check "$scratch/small/summary.json" 342 1026 1541

"$ldemfem" --dry-run --quiet --set "Output directory=$scratch/large" \
  --set "Specimen/Width=3.5" --set "Specimen/Height=3.5"
check "$scratch/large/summary.json" 1472802 4418406 7352801
set +e
"$ldemfem" --dry-run --quiet --set "Output directory=$scratch/huge" \
  --set "Specimen/Width=50" --set "Specimen/Height=50" 2>"$scratch/huge-stderr.txt"
status=$?
set -e
echo "b = 50 m: exit $status, stderr: $(cat "$scratch/huge-stderr.txt")"
[ "$status" -ne 0 ] || { echo "a 50 m model was not refused"; exit 1; }
[ "$(wc -l <"$scratch/huge-stderr.txt")" -eq 1 ] || { echo "not one line on stderr"; exit 1; }
grep -q "will not fit in memory: it needs an estimated 1[0-9][0-9] GiB per rank (300040002 nodes, 1500040001 bars)" \
  "$scratch/huge-stderr.txt" || { echo "message does not give the need"; exit 1; }
grep -q "GiB is available to each rank" "$scratch/huge-stderr.txt" || { echo "message does not give what is available"; exit 1; }
[ ! -e "$scratch/huge" ] || { echo "a refused model made its output directory"; exit 1; }
echo "dry-run counts: OK"
