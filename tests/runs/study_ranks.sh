#!/usr/bin/env bash
# A study under mpirun (--ranks-per-run R, doc/interface.md): four small runs
# (b = 0.025 and 0.03 m, two seeds) on 1 rank, then on 2 ranks as two groups
# of one (the default R = 1: two runs at a time, dealt in turn), on 2 ranks
# as one group of two (R = 2) and on 4 ranks as two groups of two. Expected:
# every run's curve.csv and results and the study.csv bit for bit those of
# the one-rank study; with two groups, the runs are said to run in group 1
# and group 2, and every run directory says how many ranks made it. Then the
# refusals, one line each and a non-zero exit: R that does not divide the
# ranks, and --ranks-per-run given for a single run.
#
# Usage: bash study_ranks.sh <path-to-ldemfem> <scratch-dir>
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

mpirun=(mpirun --allow-run-as-root --oversubscribe)
study=(--set "Study/Sizes=0.025, 0.03" --set "Study/Realizations=2" --set "Output/Plots=false")
runs="b0.025/seed1 b0.025/seed2 b0.03/seed1 b0.03/seed2"

results() {
  "$python" -c "import json, sys; print(json.dumps(json.load(open(sys.argv[1]))['results'], sort_keys=True))" "$1"
}
ranks() {
  "$python" -c "import json, sys; print(json.load(open(sys.argv[1]))['model']['mpi_ranks'])" "$1"
}

echo "check: the study on one rank"
"$ldemfem" "${study[@]}" --quiet --set "Output directory=one" || fail "the one-rank study failed"

compare() { # compare DIR RANKS_PER_RUN
  for run in $runs; do
    cmp -s "one/$run/curve.csv" "$1/$run/curve.csv" || fail "$1: $run/curve.csv differs from one rank's"
    [ "$(results "$1/$run/summary.json")" = "$(results "one/$run/summary.json")" ] || fail "$1: $run results differ"
    [ "$(ranks "$1/$run/summary.json")" = "$2" ] || fail "$1: $run made on $(ranks "$1/$run/summary.json") ranks, expected $2"
  done
  cmp -s one/study.csv "$1/study.csv" || fail "$1/study.csv differs from one rank's"
}

echo "check: 2 ranks, two groups of one (the default)"
"${mpirun[@]}" -np 2 "$ldemfem" "${study[@]}" --set "Output directory=two" >two.txt 2>&1 || fail "exit status $? ($(tail -3 two.txt))"
grep -q ": running (group 1 of 2)" two.txt || fail "no run in group 1"
grep -q ": running (group 2 of 2)" two.txt || fail "no run in group 2"
grep "running (group" two.txt | sed 's/^/  /'
compare two 1

echo "check: 2 ranks, one group of two"
"${mpirun[@]}" -np 2 "$ldemfem" "${study[@]}" --ranks-per-run 2 --quiet --set "Output directory=shared" || fail "exit status $?"
compare shared 2

echo "check: 4 ranks, two groups of two"
"${mpirun[@]}" -np 4 "$ldemfem" "${study[@]}" --ranks-per-run 2 --set "Output directory=four" >four.txt 2>&1 || fail "exit status $? ($(tail -3 four.txt))"
grep -q ": running (group 2 of 2)" four.txt || fail "no run in group 2"
compare four 2

echo "check: refusals"
"${mpirun[@]}" -np 3 "$ldemfem" "${study[@]}" --ranks-per-run 2 --set "Output directory=three" >stdout.txt 2>stderr.txt
status=$?
echo "  3 ranks in groups of 2: exit $status, $(grep "ldemfem: error" stderr.txt)"
[ "$status" -ne 0 ] || fail "3 ranks in groups of 2 accepted"
[ "$(grep -c "ldemfem: error" stderr.txt)" -eq 1 ] || fail "not one error line"
grep -q "the 3 ranks of mpirun do not form groups of 2" stderr.txt || fail "message does not say why"
"$ldemfem" --ranks-per-run 1 --set "Output directory=single" >stdout.txt 2>stderr.txt
status=$?
echo "  a single run: exit $status, $(cat stderr.txt)"
[ "$status" -ne 0 ] || fail "--ranks-per-run for a single run accepted"
[ "$(wc -l <stderr.txt)" -eq 1 ] || fail "not one line on stderr"
grep -q "only a study's runs are shared out" stderr.txt || fail "message does not say why"

if [ "$failures" -ne 0 ]; then
  echo "study_ranks: $failures failure(s)"
  exit 1
fi
echo "study_ranks: all checks passed"
