#!/usr/bin/env bash
# The hybrid's defaults (doc/hybrid.md section 11): Coupling/Enabled = true
# alone takes the automatic band (Lattice height = 0) and overlap (Overlap
# width = 0) and the calibrated damage law, says what it took and why in one
# console line and in summary.json's model.coupling, and warns when its far
# field's strain at the peak approaches the strain at which the lattice
# would do what the far field cannot. Expected:
# - the default specimen (b = 0.05 m, 10 modules high) is below the band's
#   floor: one line says the whole specimen is lattice, and the run is the
#   full lattice's, curve.csv and results byte for byte;
# - a dry run at b = 1 m takes a band of 0.2 m (40 of 200 modules) and
#   overlaps of 2 modules with the damage law, in the line and the summary;
# - at b = 0.2 m (the least band, 20 of 40 modules), an elastic far field
#   pulled to a strain of 2e-5 (0.18 of the bars' mean eps_p, 1.09e-4) is
#   not warned about, pulled to 1e-4 (0.92 eps_p, above the 0.5 eps_p
#   warned) it is, in one line on stderr (also with --quiet, which prints
#   nothing else) and in summary.json's results.far_field_strain; a damaged
#   far field whose curve (Coupling/Damage curve) ends at 4e-5 likewise: not
#   at 2e-5, warned at 1e-4 (above 1.1 of its last strain);
# - a negative Lattice height or Overlap width, a band too low for two
#   automatic overlaps and a band above the specimen are each refused in
#   one line naming the entry, before anything is written.
#
# Usage: bash hybrid_auto.sh <path-to-ldemfem> <scratch-dir>
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

echo "check: the default specimen with Coupling/Enabled = true is the full lattice"
"$ldemfem" --set "Output/Plots=false" --set "Coupling/Enabled=true" \
  --set "Output directory=small" >small.txt || fail "the small run failed"
"$ldemfem" --quiet --set "Output/Plots=false" --set "Output directory=lattice" \
  || fail "the full lattice run failed"
line=$(grep '^hybrid: ' small.txt)
echo "  $line"
[ "$(grep -c '^hybrid: ' small.txt)" -eq 1 ] || fail "not one line about the band"
grep -q "the whole specimen is lattice" <<<"$line" || fail "the line does not say the whole specimen is lattice"
cmp -s small/curve.csv lattice/curve.csv || fail "curve.csv differs from the full lattice's"
same_results small lattice || fail "results differ from the full lattice's"
grep -q "ldemfem: warning" small.txt && fail "a full lattice warned about its far field"
"$python" - <<'PY' || fail "model.coupling of the small run"
import json, sys
c = json.load(open("small/summary.json"))["model"]["coupling"]
print("  model.coupling:", c)
sys.exit(0 if c["hybrid"] is False and c["automatic_band"] and c["band_modules"] == 20
         and c["height_modules"] == 10 and "whole specimen" in c["reason"] else 1)
PY

echo "check: a dry run at b = 1 m takes 0.2 b and overlaps of 2 modules"
"$ldemfem" --dry-run --set "Specimen/Width=1" --set "Specimen/Height=1" \
  --set "Coupling/Enabled=true" --set "Output directory=dry1" >dry1.txt || fail "the dry run failed"
line=$(grep '^hybrid: ' dry1.txt)
echo "  $line"
grep -q "lattice band 0.2 m (40 of 200 modules), overlaps 0.01 m (2 modules), far field damage: automatic: 0.2 of the height" <<<"$line" \
  || fail "the line does not give the band"
"$python" - <<'PY' || fail "model.coupling of the dry run"
import json, sys
s = json.load(open("dry1/summary.json"))
c = s["model"]["coupling"]
sys.exit(0 if c["hybrid"] and c["lattice_height"] == 0.2 and c["overlap_width"] == 0.01
         and c["band_modules"] == 40 and c["overlap_modules"] == 2 and c["far_field_law"] == "damage"
         and s["model"]["modules"] == [200, 40, 1] else 1)
PY

echo "check: the far field's strain against the lattice's first-damage strain"
printf 'strain,damage\n0,0\n2e-05,0\n4e-05,0.05\n' >short-curve.csv
b02=(--set "Specimen/Width=0.2" --set "Specimen/Height=0.2" --set "Coupling/Enabled=true"
  --set "Output/Plots=false" --set "Output/Field interval=1")
# name, law, final displacement [m] (strain x 0.2 m), whether it must warn,
# the reference it is compared with.
for run in "elastic-low elastic 4e-6 no first_damage" "elastic-high elastic 2e-5 yes first_damage" \
  "damage-low damage 4e-6 no calibrated_peak" "damage-high damage 2e-5 yes calibrated_peak"; do
  read -r name law u warn kind <<<"$run"
  "$ldemfem" "${b02[@]}" --set "Coupling/Far field law=$law" --set "Coupling/Damage curve=short-curve.csv" \
    --set "Loading/Final displacement=$u" --set "Output directory=$name" >"$name.txt" 2>"$name.err" \
    || fail "the $name run failed"
  grep -q "lattice band 0.1 m (20 of 40 modules)" "$name.txt" || fail "$name: not the least band"
  # The warning goes to stderr, and only it.
  n=$(grep -c '^ldemfem: warning: ' "$name.err")
  [ "$(grep -c . "$name.err")" -eq "$n" ] || fail "$name: stderr has more than the warning"
  echo "  $name: $n warning line(s) $(grep '^ldemfem: warning: ' "$name.err" | cut -c1-150)"
  if [ "$warn" = yes ]; then [ "$n" -eq 1 ] || fail "$name: not warned in one line"; else
    [ "$n" -eq 0 ] || fail "$name: warned"; fi
  "$python" - "$name" "$warn" "$kind" <<'PY' || fail "$1: results.far_field_strain"
import json, sys
name, warn, kind = sys.argv[1:]
f = json.load(open(name + "/summary.json"))["results"]["far_field_strain"]
print("    at_peak %.3g, reference %.3g (%s), fraction %g, warning %s"
      % (f["at_peak"], f["reference"], f["reference_kind"], f["warning_fraction"], f["warning"]))
line = [l.rstrip("\n") for l in open(name + ".err") if l.startswith("ldemfem: warning: ")]
ok = f["warning"] == (warn == "yes") and f["reference_kind"] == kind and f["at_peak"] > 0
ok = ok and (f["message"] == line[0] if line else f["message"] is None)
sys.exit(0 if ok else 1)
PY
done

echo "check: --quiet prints nothing but the warning (on stderr)"
"$ldemfem" --quiet "${b02[@]}" --set "Coupling/Far field law=elastic" \
  --set "Loading/Final displacement=2e-5" --set "Output directory=quiet" >quiet.txt 2>quiet.err \
  || fail "the quiet run failed"
[ -s quiet.txt ] && fail "--quiet printed on stdout: $(head -2 quiet.txt)"
[ "$(grep -c '^ldemfem: warning: ' quiet.err)" -eq 1 ] && [ "$(grep -c . quiet.err)" -eq 1 ] \
  || fail "--quiet: not the one warning line on stderr: $(cat quiet.err)"
cmp -s quiet.err elastic-high.err || fail "--quiet: another warning than without it"

echo "check: bad input is refused with one message"
for bad in "Coupling/Lattice height=-0.01" "Coupling/Overlap width=-0.01" \
  "Coupling/Lattice height=0.015" "Coupling/Lattice height=0.3"; do
  "$ldemfem" --quiet "${b02[@]}" --set "$bad" --set "Output directory=bad" 2>bad.txt \
    && fail "'$bad' was accepted"
  echo "  $bad: $(cat bad.txt)"
  [ "$(grep -c . bad.txt)" -eq 1 ] || fail "'$bad': not one line"
  grep -q "${bad%%=*}" bad.txt || fail "'$bad': the message does not name the entry"
  [ -d bad ] && fail "'$bad': an output directory was made"
done

[ "$failures" = 0 ] || { echo "hybrid_auto: $failures failure(s)"; exit 1; }
echo "hybrid_auto: all checks passed"
