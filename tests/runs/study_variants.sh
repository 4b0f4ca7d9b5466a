#!/usr/bin/env bash
# A study over variants (Study/Vary, Study/Values; doc/interface.md): the
# granite on a coarse lattice (L = 0.01 m; b = 0.1, 0.2, 0.4 m, two seeds)
# with clamped (true) and frictionless (false) platens. Checks that
#  - each variant has its own series directory, <study>/<value>, whose
#    study.csv and runs are bit for bit those of the same study run alone
#    with --set "Grips/Lateral restraint=false";
#  - bounds.csv has one row per variant, whose s_ductile and s_brittle are
#    where the series' delta_50 / delta_c (ratio of the means) falls to 1.4
#    and to 1.05, linear in s between sizes (recomputed here from study.csv),
#    NaN where the series does not get there, with the standard deviation
#    and the count of the seeds' own bounds (recomputed from summary.json);
#  - Study/Slenderness sets H = Slenderness x b (varied: 1 and 2);
#  - bad variants are refused with one line naming the value or the entry.
#
# Usage: bash study_variants.sh <path-to-ldemfem> <scratch-dir>
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

coarse=(--set "Lattice/Module size=0.01" --set "Specimen/Thickness=0.01"
  --set "Study/Sizes=0.1, 0.2, 0.4" --set "Study/Realizations=2" --set "Output/Plots=false" --quiet)

echo "check: the study over Grips/Lateral restraint = true; false"
"$ldemfem" "${coarse[@]}" --set "Study/Vary=Grips/Lateral restraint" --set "Study/Values=true; false" \
  --set "Output directory=variants" || fail "the study over variants failed"
"$ldemfem" "${coarse[@]}" --set "Grips/Lateral restraint=false" --set "Output directory=alone" \
  || fail "the study of one variant alone failed"
cmp -s variants/false/study.csv alone/study.csv || fail "the variant's study.csv differs from the study alone"
for run in b0.1/seed1 b0.2/seed2 b0.4/seed1; do
  cmp -s "variants/false/$run/curve.csv" "alone/$run/curve.csv" || fail "variant false: $run/curve.csv differs"
done
[ -f variants/true/study.csv ] || fail "no variants/true/study.csv"

"$python" - <<'PY' || fail "bounds.csv does not hold the series' bounds"
import csv, json, math, statistics, sys
E, Gf = 75e9, 1300.0

def crossing(points, level):
    points = sorted(points, key=lambda p: -p[0])
    for (sa, ra), (sb, rb) in zip(points, points[1:]):
        if ra > level and rb <= level:
            return sa + (level - ra) * (sb - sa) / (rb - ra)
        if ra <= level:
            break
    return math.nan

def same(a, b):
    return (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=1e-12)

rows = list(csv.DictReader(open("variants/bounds.csv")))
bad = 0
if [r["variant"] for r in rows] != ["true", "false"]:
    print("  variants", [r["variant"] for r in rows]); sys.exit(1)
found = set()
for row in rows:
    study = list(csv.DictReader(open(f"variants/{row['variant']}/study.csv")))
    mean = [(float(r["s"]), float(r["delta_50_mean"]) / float(r["delta_c_mean"])) for r in study]
    seeds = []
    for seed in (1, 2):
        points = []
        for b in ("0.1", "0.2", "0.4"):
            res = json.load(open(f"variants/{row['variant']}/b{b}/seed{seed}/summary.json"))["results"]
            s = math.sqrt(Gf * E) / (res["sigma_p"] * math.sqrt(float(b)))
            points.append((s, res["delta_50"] / res["delta_c"]))
        seeds.append(points)
    for key, level in (("s_ductile", 1.4), ("s_brittle", 1.05)):
        want = crossing(mean, level)
        own = [crossing(p, level) for p in seeds]
        own = [v for v in own if not math.isnan(v)]
        sd = statistics.stdev(own) if len(own) > 1 else math.nan
        got, got_sd, got_n = float(row[key]), float(row[key + "_sd"]), int(row["seeds_" + key[2:]])
        ok = same(got, want) and same(got_sd, sd) and got_n == len(own)
        print(f"  {row['variant']}: {key} {got:.5g} (by hand {want:.5g}), sd {got_sd:.3g} ({sd:.3g}), "
              f"seeds {got_n} ({len(own)}) {'ok' if ok else 'MISMATCH'}")
        bad += not ok
        found.add((key, math.isnan(got)))
# This lattice crosses 1.4 within b = 0.1-0.4 m and does not reach 1.05.
if ("s_ductile", False) not in found or ("s_brittle", True) not in found:
    print("  expected a crossing of 1.4 and none of 1.05:", found); bad += 1
sys.exit(1 if bad else 0)
PY

echo "check: Study/Slenderness varied"
"$ldemfem" --set "Study/Sizes=0.05" --set "Study/Vary=Study/Slenderness" --set "Study/Values=1; 2" \
  --set "Output directory=slender" --dry-run --quiet || fail "the slenderness study failed"
for pair in "1 10" "2 20"; do
  set -- $pair
  n_y=$("$python" -c "import json; print(json.load(open('slender/$1/b0.05/seed1/summary.json'))['model']['modules'][1])")
  [ "$n_y" = "$2" ] || fail "Slenderness $1: $n_y modules high, expected $2"
done

echo "check: refusals"
refused() { # refused WHAT EXPECTED ARGS...
  local what=$1 expected=$2
  shift 2
  "$ldemfem" --set "Study/Sizes=0.05" --set "Output directory=refused" --quiet "$@" >stdout.txt 2>stderr.txt
  local status=$?
  echo "  $what: exit $status, $(cat stderr.txt)"
  [ "$status" -ne 0 ] || fail "$what accepted"
  [ "$(wc -l <stderr.txt)" -eq 1 ] || fail "$what: not one line on stderr"
  grep -qF "$expected" stderr.txt || fail "$what: message does not say \"$expected\""
}
refused "a value the entry does not take" 'Study/Values entry "maybe" of Study/Vary = Grips/Lateral restraint' \
  --set "Study/Vary=Grips/Lateral restraint" --set "Study/Values=true; maybe"
refused "an unknown entry" 'did you mean "Grips/Lateral restraint"' \
  --set "Study/Vary=Grips/Lateral restrant" --set "Study/Values=true"
refused "the study's own axis" "only Study/Slenderness and Study/Thickness can be varied" \
  --set "Study/Vary=Study/Realizations" --set "Study/Values=2"
refused "Vary without Values" "Study/Vary = Grips/Type needs Study/Values" --set "Study/Vary=Grips/Type"
[ ! -e refused ] || fail "a refused study made its directory"

if [ "$failures" -ne 0 ]; then
  echo "study_variants: $failures failure(s)"
  exit 1
fi
echo "study_variants: all checks passed"
