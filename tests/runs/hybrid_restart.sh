#!/usr/bin/env bash
# Checkpoint/restart of the hybrid (Coupling/Enabled; doc/outputs.md,
# "Checkpoints and restart"; doc/hybrid.md section 8): the b = 0.1 m
# specimen of hybrid_run.sh (lattice band of half the height, overlaps of 2
# modules, 2D far field) run to complete failure with a checkpoint every
# 2000 steps (5 checkpoints, the newest two kept). Expected:
# - a copy of the finished run with its newest checkpoint deleted, continued
#   with --restart from the older one: curve.csv, fields.pvd and the
#   "results" of summary.json byte for byte those of the run;
# - SIGTERM to a running hybrid writes a checkpoint, says so (the lattice's
#   message) and exits non-zero without summary.json; its restart gives the
#   same curve.csv;
# - the same run on 2 MPI ranks, restarted on 2 ranks from its older
#   checkpoint: curve.csv and results byte for byte those of the 2-rank run;
# - the 1-rank checkpoint continued on 2 ranks and the 2-rank one on 1 rank
#   (the far fields are saved in the order of their support points, the
#   same for any number of ranks): time, displacement, damaged and broken
#   bars of curve.csv equal, the other columns and the numbers of results
#   within 1e-9 of each column's largest |value| (the round-off bound of
#   doc/hybrid.md section 9 between numbers of ranks);
# - the same run between rotating frictionless grips (Grips/Type = rotating,
#   Lateral restraint = false: the FE faces hinged platens whose rotation,
#   spin and moment are saved), restarted from its older checkpoint:
#   curve.csv and results byte for byte, platen_rotation_at_peak included.
#
# Usage: bash hybrid_restart.sh <path-to-ldemfem> <scratch-dir>
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

interval=2000
mpirun=(mpirun --allow-run-as-root --oversubscribe)
opts=(--quiet --set "Specimen/Width=0.1" --set "Specimen/Height=0.1"
  --set "Coupling/Enabled=true" --set "Coupling/Lattice height=0.05"
  --set "Coupling/Overlap width=0.01" --set "Coupling/Far field law=elastic" --set "Output/Plots=false"
  --set "Output/Checkpoint interval=$interval")

for n in 1 2; do
  echo "check: the hybrid run to failure on $n rank(s), a checkpoint every $interval steps"
  "${mpirun[@]}" -np "$n" "$ldemfem" "${opts[@]}" --set "Output directory=np$n" \
    || fail "the run on $n ranks failed"
  echo "  $(grep -c . "np$n/curve.csv") lines of curve.csv; kept: $(cd "np$n" && ls checkpoint-*.h5 | tr '\n' ' ')"
  [ "$(ls np$n/checkpoint-*.h5 | wc -l)" -eq 2 ] || fail "np$n: not two checkpoints kept"
done

echo "check: restart on 1 rank from the older checkpoint gives the same files"
restart_older np1 restart1
cmp -s np1/curve.csv restart1/curve.csv || fail "curve.csv differs after the restart"
cmp -s np1/fields.pvd restart1/fields.pvd || fail "fields.pvd differs after the restart"
same_results np1 restart1 || fail "results differ after the restart"

echo "check: SIGTERM writes a checkpoint and stops; the restart gives the same curve.csv"
terminate_and_restart term 200 "${opts[@]}" --set "Output directory=term"
cmp -s np1/curve.csv term/curve.csv || fail "curve.csv differs after SIGTERM and restart"
same_results np1 term || fail "results differ after SIGTERM and restart"

echo "check: restart on 2 ranks of the 2-rank run gives the same files"
restart_older np2 restart2 "${mpirun[@]}" -np 2
cmp -s np2/curve.csv restart2/curve.csv || fail "curve.csv differs after the 2-rank restart"
same_results np2 restart2 || fail "results differ after the 2-rank restart"

echo "check: the 1-rank checkpoint continued on 2 ranks, the 2-rank one on 1 rank"
restart_older np1 cross12 "${mpirun[@]}" -np 2
restart_older np2 cross21
for pair in "np1 cross12" "np2 cross21"; do
  # shellcheck disable=SC2086
  "$python" "$support/compare_runs.py" $pair --bound 1e-9 \
    || fail "a restart on another number of ranks differs beyond round-off ($pair)"
done

echo "check: rotating frictionless grips, restart from the older checkpoint gives the same files"
"$ldemfem" "${opts[@]}" --set "Grips/Type=rotating" --set "Grips/Lateral restraint=false" \
  --set "Output directory=rotating" || fail "the rotating run failed"
grep -q platen_rotation_at_peak rotating/summary.json || fail "no platen_rotation_at_peak"
restart_older rotating restart-rotating
cmp -s rotating/curve.csv restart-rotating/curve.csv || fail "curve.csv differs after the rotating restart"
same_results rotating restart-rotating || fail "results differ after the rotating restart"

[ "$failures" = 0 ] || { echo "hybrid_restart: $failures failure(s)"; exit 1; }
echo "hybrid_restart: all checks passed"
