#!/usr/bin/env bash
# A study in one command (subsection Study): two sizes (b = 0.025 and 0.03 m,
# 5x5x1 and 6x6x1 modules of L = 0.005 m) times two seeds. Checks that
#  - every run has its own directory b<b>/seed<seed> with a summary.json;
#  - study.csv has one row per size whose means and CVs (sample standard
#    deviation over the mean) equal those of the runs' summary.json files,
#    and s, s_ldem are those of Eq. 1 and 14 from the mean sigma_p;
#  - a second invocation runs nothing new and leaves the runs untouched;
#  - a run whose summary.json is gone (an interrupted study) is run again,
#    and only that one;
#  - a study whose parameters changed refuses to mix in the old runs
#    (non-zero exit, one line naming the run directory), results untouched;
#  - entries that do not define the model (Output/Progress interval) may
#    change, and an entry missing from a finished run's parameters.prm (one
#    added to the code since) counts with its default: at its default the
#    run is reused, at another value refused;
#  - --study-member K makes only run K and writes no study.csv; a K beyond the
#    study is refused with one line;
#  - --study-collect DIR writes the same study.csv from the finished runs and
#    runs nothing; with a run unfinished it refuses, naming the run, and with
#    --partial it leaves that size out;
#  - the four runs started side by side as four processes (--study-member
#    1..4, a new directory) all succeed and collect to the same study.csv;
#  - a dog-bone study's s is Eq. 1 with R = the neck width, the s of its
#    run's summary.json.
#
# Usage: bash study_small.sh <path-to-ldemfem> <scratch-dir>
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

study=(--set "Output directory=study" --set "Study/Sizes=0.025, 0.03"
  --set "Study/Realizations=2" --set "Output/Plots=false")

echo "check: first invocation runs 4 runs"
"$ldemfem" "${study[@]}" >first.txt 2>&1 || fail "exit status $?"
n_running=$(grep -c ": running$" first.txt)
[ "$n_running" -eq 4 ] || fail "$n_running runs started, expected 4"
for dir in study/b0.025/seed1 study/b0.025/seed2 study/b0.03/seed1 study/b0.03/seed2; do
  [ -f "$dir/summary.json" ] || fail "no $dir/summary.json"
done

echo "check: study.csv against the runs' summary.json"
"$python" - <<'PY' || fail "study.csv does not match the runs"
import csv, json, math, sys
rows = list(csv.DictReader(open("study/study.csv")))
bad = 0
if len(rows) != 2:
    print(f"  {len(rows)} rows, expected 2"); sys.exit(1)
E, Gf, d_eq = 75e9, 1300.0, 1.465
for row, b in zip(rows, ("0.025", "0.03")):
    runs = [json.load(open(f"study/b{b}/seed{s}/summary.json"))["results"] for s in (1, 2)]
    for key in ("sigma_p", "delta_c", "delta_u", "delta_50"):
        x = [r[key] for r in runs]
        mean = sum(x) / 2
        cv = math.sqrt(sum((v - mean) ** 2 for v in x) / 1) / mean
        got_mean, got_cv = float(row[key + "_mean"]), float(row[key + "_cv"])
        ok = math.isclose(got_mean, mean, rel_tol=1e-12) and math.isclose(got_cv, cv, rel_tol=1e-9)
        print(f"  b {b} {key}: mean {got_mean:.6g} (runs {mean:.6g}), cv {got_cv:.4g} (runs {cv:.4g}) {'ok' if ok else 'MISMATCH'}")
        bad += not ok
    sigma = float(row["sigma_p_mean"])
    s = math.sqrt(Gf * E) / (sigma * math.sqrt(float(b)))
    s_ldem = math.sqrt(d_eq / float(b))
    ok = math.isclose(float(row["s"]), s, rel_tol=1e-12) and math.isclose(float(row["s_ldem"]), s_ldem, rel_tol=1e-12)
    print(f"  b {b}: s {float(row['s']):.6g} (Eq. 1: {s:.6g}), s_ldem {float(row['s_ldem']):.6g} (Eq. 14: {s_ldem:.6g}) {'ok' if ok else 'MISMATCH'}")
    bad += not ok
sys.exit(1 if bad else 0)
PY

echo "check: a second invocation runs nothing"
md5sum study/b*/seed*/summary.json study/b*/seed*/curve.csv >before.md5
cp study/study.csv study-before.csv
"$ldemfem" "${study[@]}" >second.txt 2>&1 || fail "exit status $?"
n_running=$(grep -c ": running$" second.txt)
n_skipped=$(grep -c "finished before, skipped" second.txt)
echo "  $n_running started, $n_skipped skipped"
[ "$n_running" -eq 0 ] || fail "$n_running runs started again"
[ "$n_skipped" -eq 4 ] || fail "$n_skipped runs skipped, expected 4"
md5sum -c --quiet before.md5 || fail "finished runs were changed"
cmp -s study/study.csv study-before.csv || fail "study.csv changed"

echo "check: an interrupted study runs what is missing"
rm study/b0.03/seed2/summary.json
"$ldemfem" "${study[@]}" >third.txt 2>&1 || fail "exit status $?"
n_running=$(grep -c ": running$" third.txt)
grep -q "run 4 of 4, b = 0.03 m, seed 2: running" third.txt || fail "b0.03/seed2 not run again"
[ "$n_running" -eq 1 ] || fail "$n_running runs started, expected 1"
cmp -s study/study.csv study-before.csv || fail "study.csv differs after the rerun of the same seed"
md5sum study/b*/seed*/summary.json study/b*/seed*/curve.csv study/study.csv >before.md5

echo "check: other parameters are refused"
"$ldemfem" "${study[@]}" --set "Material/Density=2500" >stdout.txt 2>stderr.txt
status=$?
echo "  exit $status, stderr: $(cat stderr.txt)"
[ "$status" -ne 0 ] || fail "exit status 0"
[ "$(wc -l <stderr.txt)" -eq 1 ] || fail "not one line on stderr"
grep -q "study/b0.025/seed1 holds a finished run with other parameters" stderr.txt || fail "message does not name the run"
grep -q "Material/Density = 2700 (now 2500)" stderr.txt || fail "message does not name the difference"
md5sum -c --quiet before.md5 || fail "results changed by a refused study"

echo "check: entries that do not define the model may change"
"$ldemfem" "${study[@]}" --set "Output/Progress interval=7" >fourth.txt 2>&1 || fail "exit status $?"
[ "$(grep -c "finished before, skipped" fourth.txt)" -eq 4 ] || fail "finished runs not reused"
md5sum -c --quiet before.md5 || fail "results changed"

echo "check: an entry missing from a finished run's parameters.prm counts with its default"
grep -q "set Hold kinetic fraction" study/b0.025/seed1/parameters.prm || fail "no Hold kinetic fraction entry to remove"
sed -i '/set Hold kinetic fraction/d' study/b0.025/seed1/parameters.prm
"$ldemfem" "${study[@]}" >fifth.txt 2>&1 || fail "exit status $? with the entry at its default"
[ "$(grep -c "finished before, skipped" fifth.txt)" -eq 4 ] || fail "the run without the entry was not reused"
"$ldemfem" "${study[@]}" --set "Loading/Hold kinetic fraction=0.002" >stdout.txt 2>stderr.txt
status=$?
echo "  at another value: exit $status, stderr: $(cat stderr.txt)"
[ "$status" -ne 0 ] || fail "a changed new entry was accepted"
grep -q "Loading/Hold kinetic fraction = 0.001 (now 0.002)" stderr.txt || fail "message does not name the new entry"

echo "check: --study-member K makes run K only"
cp study/b0.03/seed1/curve.csv run3-curve.csv
rm study/b0.03/seed1/summary.json study/study.csv
"$ldemfem" "${study[@]}" --study-member 3 >sixth.txt 2>&1 || fail "exit status $?"
[ "$(grep -c ": running$" sixth.txt)" -eq 1 ] || fail "not exactly one run made"
grep -q "run 3 of 4, b = 0.03 m, seed 1: running" sixth.txt || fail "run 3 was not b0.03/seed1"
[ -f study/b0.03/seed1/summary.json ] || fail "run 3 wrote no summary.json"
[ ! -f study/study.csv ] || fail "--study-member wrote study.csv"
cmp -s study/b0.03/seed1/curve.csv run3-curve.csv || fail "run 3 made another curve.csv"
"$ldemfem" "${study[@]}" --study-member 5 >stdout.txt 2>stderr.txt
status=$?
echo "  --study-member 5: exit $status, stderr: $(cat stderr.txt)"
[ "$status" -ne 0 ] || fail "--study-member 5 of 4 accepted"
[ "$(wc -l <stderr.txt)" -eq 1 ] || fail "not one line on stderr"
grep -q "the study has 4 runs" stderr.txt || fail "message does not say how many runs"

echo "check: --study-collect writes study.csv from the finished runs, running nothing"
"$ldemfem" --study-collect study >seventh.txt 2>&1 || fail "exit status $?"
[ "$(grep -c ": running$" seventh.txt)" -eq 0 ] || fail "--study-collect ran something"
cmp -s study/study.csv study-before.csv || fail "study.csv collected after --study-member differs"
mv study/b0.025/seed2/summary.json seed2-summary.json
"$ldemfem" --study-collect study >stdout.txt 2>stderr.txt
status=$?
echo "  with run 2 unfinished: exit $status, stderr: $(cat stderr.txt)"
[ "$status" -ne 0 ] || fail "--study-collect accepted an unfinished run"
grep -q "study/b0.025/seed2 (run 2) has not finished" stderr.txt || fail "message does not name the run"
"$ldemfem" --study-collect study --partial >partial.txt 2>&1 || fail "--study-collect --partial: exit status $?"
grep -q "b = 0.025 m left out" partial.txt || fail "--partial does not name the size left out"
[ "$(wc -l <study/study.csv)" -eq 2 ] || fail "--partial: study.csv has not one row"
tail -n 1 study/study.csv | cmp -s - <(tail -n 1 study-before.csv) || fail "--partial: the row of b = 0.03 m differs"
mv seed2-summary.json study/b0.025/seed2/summary.json

echo "check: four --study-member processes side by side"
side=(--set "Output directory=side" --set "Study/Sizes=0.025, 0.03"
  --set "Study/Realizations=2" --set "Output/Plots=false")
pids=()
for k in 1 2 3 4; do
  "$ldemfem" "${side[@]}" --study-member $k --quiet >side$k.txt 2>&1 &
  pids+=($!)
done
for k in 1 2 3 4; do
  wait "${pids[$((k - 1))]}" || fail "--study-member $k side by side: exit status $? ($(cat side$k.txt))"
done
"$ldemfem" --study-collect side --quiet || fail "--study-collect side: exit status $?"
cmp -s side/study.csv study-before.csv || fail "the study run side by side gives another study.csv"

echo "check: a dog-bone study's s takes R = the neck width"
bone=(--set "Output directory=bone" --set "Study/Sizes=0.05" --set "Study/Realizations=1"
  --set "Output/Plots=false" --set "Specimen/Shape=dogbone" --set "Specimen/Height=0.075")
"$ldemfem" "${bone[@]}" --quiet >bone.txt 2>&1 || fail "dog-bone study: exit status $? ($(cat bone.txt))"
"$python" - <<'PY' || fail "the dog-bone study's s is not that of its run"
import csv, json, math, sys
row = next(csv.DictReader(open("bone/study.csv")))
run = json.load(open("bone/b0.05/seed1/summary.json"))["results"]
E, Gf, neck = 75e9, 1300.0, 0.6 * 0.05
s = math.sqrt(Gf * E) / (float(row["sigma_p_mean"]) * math.sqrt(neck))
ok = math.isclose(float(row["s"]), s, rel_tol=1e-12) and math.isclose(float(row["s"]), run["s"], rel_tol=1e-12)
print(f"  s {float(row['s']):.6g} (Eq. 1 with R = neck: {s:.6g}; summary.json: {run['s']:.6g}) {'ok' if ok else 'MISMATCH'}")
sys.exit(0 if ok else 1)
PY

if [ "$failures" -ne 0 ]; then
  echo "study_small: $failures failure(s)"
  exit 1
fi
echo "study_small: all checks passed"
