#!/usr/bin/env bash
# The lattice shared among MPI ranks (doc/performance.md, "MPI"): a 20x20x1
# granite specimen run to failure on 1, 2 and 3 ranks (mpirun) gives bit for
# bit the same curve.csv, the same "results" in summary.json and the same
# field files (fields.pvd and every lattice-*.vtu). A checkpoint written by
# the 2-rank run, continued on 3 ranks, gives the same curve.csv again; so
# does a dog-bone specimen (missing modules) held by its first module, on 3
# ranks. Then the refusals, one line each and a non-zero exit: more ranks than blocks of
# nodes, for the full lattice and for a hybrid's lattice band (the hybrid on
# several ranks: tests/runs/hybrid_ranks.sh).
#
# Usage: bash mpi_ranks.sh <path-to-ldemfem> <scratch-dir>
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

mpirun=(mpirun --allow-run-as-root --oversubscribe)
opts=(--quiet --set "Specimen/Width=0.1" --set "Specimen/Height=0.1"
  --set "Output/Plots=false" --set "Output/Checkpoint interval=4000")

for n in 1 2 3; do
  echo "check: the run on $n rank(s)"
  "${mpirun[@]}" -np "$n" "$ldemfem" "${opts[@]}" --set "Output directory=np$n" \
    || fail "the run on $n ranks failed"
done

results() {
  "$python" -c "import json, sys; print(json.dumps(json.load(open(sys.argv[1]))['results'], sort_keys=True))" "$1"
}
ranks() {
  "$python" -c "import json, sys; print(json.load(open(sys.argv[1]))['model']['mpi_ranks'])" "$1"
}
reference=$(results np1/summary.json)
echo "  1 rank: $(($(wc -l <np1/curve.csv) - 1)) rows of curve.csv, $(ls np1/fields | wc -l) field files;" \
  "sigma_p $("$python" -c "import json; print(json.load(open('np1/summary.json'))['results']['sigma_p'])") Pa"
for n in 2 3; do
  [ "$(ranks np$n/summary.json)" = "$n" ] || fail "summary.json of the $n-rank run says $(ranks np$n/summary.json) ranks"
  cmp -s np1/curve.csv np$n/curve.csv || fail "curve.csv on $n ranks differs from 1 rank"
  [ "$(results np$n/summary.json)" = "$reference" ] || fail "results on $n ranks differ from 1 rank"
  cmp -s np1/fields.pvd np$n/fields.pvd || fail "fields.pvd on $n ranks differs"
  for f in np1/fields/*.vtu; do
    cmp -s "$f" "np$n/fields/$(basename "$f")" || fail "$(basename "$f") on $n ranks differs"
  done
  echo "  $n ranks: curve.csv, results and $(ls np$n/fields | wc -l) field files compared"
done

echo "check: the 2-rank run's checkpoint continued on 3 ranks"
checkpoint=$(cd np2 && ls checkpoint-*.h5 | tail -1)
"${mpirun[@]}" -np 3 "$ldemfem" --quiet --restart np2 || fail "the restart on 3 ranks failed"
cmp -s np1/curve.csv np2/curve.csv || fail "curve.csv continued on 3 ranks from $checkpoint differs"
[ "$(results np2/summary.json)" = "$reference" ] || fail "results continued on 3 ranks differ"
echo "  continued from $checkpoint: curve.csv and results compared"

echo "check: a dog-bone (missing modules) with a held first module, to 30 um, on 1 and 3 ranks"
dog=(--quiet --set "Specimen/Shape=dogbone" --set "Specimen/Width=0.1"
  --set "Specimen/Height=0.15" --set "Grips/Held depth=0.005"
  --set "Loading/Final displacement=3e-5" --set "Output/Plots=false")
for n in 1 3; do
  "${mpirun[@]}" -np "$n" "$ldemfem" "${dog[@]}" --set "Output directory=dog$n" \
    || fail "the dog-bone on $n ranks failed"
done
cmp -s dog1/curve.csv dog3/curve.csv || fail "the dog-bone's curve.csv on 3 ranks differs"
[ "$(results dog3/summary.json)" = "$(results dog1/summary.json)" ] || fail "the dog-bone's results on 3 ranks differ"
echo "  $(($(wc -l <dog1/curve.csv) - 1)) rows of curve.csv compared"

echo "check: refusals"
refused() { # <what> <expected text> <command...>
  local what=$1 text=$2
  shift 2
  "$@" >out.txt 2>err.txt && fail "$what was not refused"
  grep -q "$text" err.txt || fail "$what: no message with '$text': $(head -c 300 err.txt)"
  [ "$(grep -c '^ldemfem: error' err.txt)" = 1 ] || fail "$what: not exactly one error line"
  echo "  $what: $(grep '^ldemfem: error' err.txt)"
}
refused "3 ranks for a 4x4 lattice" "too few for 3 MPI ranks" \
  "${mpirun[@]}" -np 3 "$ldemfem" --quiet --set "Specimen/Width=0.02" \
  --set "Specimen/Height=0.02" --set "Output directory=small"
refused "3 ranks for a hybrid's 4x6 lattice band" "too few for 3 MPI ranks" \
  "${mpirun[@]}" -np 3 "$ldemfem" --quiet --set "Specimen/Width=0.02" \
  --set "Specimen/Height=0.05" --set "Coupling/Enabled=true" \
  --set "Coupling/Lattice height=0.03" --set "Coupling/Overlap width=0.01" --set "Coupling/Far field law=elastic" \
  --set "Output directory=hybrid"

[ "$failures" = 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "all checks passed"
