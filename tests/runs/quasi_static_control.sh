#!/usr/bin/env bash
# The quasi-static limit of displacement control (Loading/Control =
# quasi-static, doc/quasi-static.md). Expected:
# - the default specimen (ductile at b = 0.05 m) is never unstable: the run is
#   the constant-rate run, curve.csv byte for byte, with no hold;
# - a brittle small specimen (b = 0.05 m, d_eq = 0.2 m, lower face clamped
#   and upper face sliding, curve row every step): at every check where the
#   criterion says unstable, K - M v_g^2 / 2 > f U_max (with a 10 % margin,
#   v_g from the recorded displacements), the grip does not move at the next
#   step; during every hold of summary.json it does not move at all; the
#   displacement never decreases; the energy balance closes to 1e-6 of the
#   external work; against constant-rate loading the peak stress is within
#   0.5 % and delta_c within 2 % (doc/quasi-static.md's tolerance; here the
#   first hold comes after the peak, so they are the same);
# - a restart from a checkpoint written in the middle of a hold, and the run
#   on 2 MPI ranks, give the same curve.csv and results, byte for byte;
# - the hybrid (b = 0.1 m, a lattice band of 0.05 m, d_eq = 0.2 m) holds too,
#   with the peak of constant-rate loading and its energy balance closed to
#   1e-5 of the external work (the constant-rate run: 2e-6).
#
# Usage: bash quasi_static_control.sh <path-to-ldemfem> <scratch-dir>
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

qs=(--set "Loading/Control=quasi-static")
quiet=(--quiet --set "Output/Plots=false")

echo "check: the default specimen is never unstable: the constant-rate run"
"$ldemfem" "${quiet[@]}" --set "Output directory=default-cr" || fail "constant-rate run failed"
"$ldemfem" "${quiet[@]}" "${qs[@]}" --set "Output directory=default-qs" || fail "quasi-static run failed"
cmp -s default-cr/curve.csv default-qs/curve.csv || fail "curve.csv differs"
"$python" - <<'PY' || fail "default-qs/summary.json"
import json, sys
r = json.load(open("default-qs/summary.json"))
g = r["results"]["grip_holds"]
print(f"  holds {g['count']}, held steps {g['held_steps']}, check every {g['check_interval_steps']} steps")
sys.exit(0 if g["count"] == 0 and g["held_steps"] == 0 and r["loading_control"] == "quasi-static" else 1)
PY

brittle=("${quiet[@]}" --set "Material/Characteristic length=0.2"
  --set "Grips/Lateral restraint=lower" --set "Output/Curve interval=1")
echo "check: a brittle specimen held while unstable"
"$ldemfem" "${brittle[@]}" --set "Output directory=brittle-cr" || fail "constant-rate run failed"
"$ldemfem" "${brittle[@]}" "${qs[@]}" --set "Output directory=brittle-qs" || fail "quasi-static run failed"
"$python" - <<'PY' || fail "the grip while unstable"
import csv, json, sys
s = json.load(open("brittle-qs/summary.json"))
cr = json.load(open("brittle-cr/summary.json"))["results"]
r = s["results"]
g = r["grip_holds"]
dt, every, f = s["time_step"], g["check_interval_steps"], g["kinetic_fraction"]
mass = 2700 * 0.05 * 0.05 * 0.005  # rho V: the lattice's mass (tests/unit/lattice_test.cc)
rows = list(csv.DictReader(open("brittle-qs/curve.csv")))
u = [0.0] + [float(x["displacement"]) for x in rows]  # u[n] after step n
K = [0.0] + [float(x["kinetic_energy"]) for x in rows]
U = [0.0] + [float(x["elastic_energy"]) for x in rows]
ok = True
def check(cond, text):
    global ok
    print(("  " if cond else "  NOT: ") + text)
    ok &= bool(cond)
check(len(rows) == s["steps"], f"a row per step: {len(rows)} rows, {s['steps']} steps")
check(all(b >= a for a, b in zip(u, u[1:])), "the displacement never decreases")
u_max, unstable, moved = 0.0, 0, []
for n in range(every, len(u) - 1, every):
    u_max = max(u_max, U[n])
    v = (u[n] - u[n - 1]) / dt
    if K[n] - 0.5 * mass * v * v > 1.1 * f * u_max:
        unstable += 1
        if u[n + 1] != u[n]:
            moved.append(n)
check(unstable > 0, f"{unstable} checks found the model unstable")
check(not moved, f"the grip moved at the step after {len(moved)} of them {moved[:5]}")
check(g["count"] >= 2 and len(g["holds"]) == g["count"], f"{g['count']} holds: {g['holds']}")
still = True
for h in g["holds"]:
    first = round(h["start"] / dt) + 1
    last = round(h["end"] / dt) if h["end"] is not None else len(u) - 1
    still &= all(u[n] == h["displacement"] for n in range(first, last + 1))
check(still, "the grip stood still through every hold")
rel = abs(r["energy_balance_error"]) / r["external_work"]
check(rel < 1e-6, f"|energy balance error| / external work = {rel:.2e} < 1e-6")
dsp = r["sigma_p"] / cr["sigma_p"] - 1
ddc = r["delta_c"] / cr["delta_c"] - 1
check(abs(dsp) <= 0.005, f"sigma_p {r['sigma_p'] / 1e6:.4f} MPa, constant rate {cr['sigma_p'] / 1e6:.4f} ({100 * dsp:+.3f} %)")
check(abs(ddc) <= 0.02, f"delta_c {r['delta_c'] * 1e6:.2f} um, constant rate {cr['delta_c'] * 1e6:.2f} ({100 * ddc:+.2f} %)")
print(f"  delta_50 / delta_c {r['delta_50_over_delta_c']:.4f}, constant rate {cr['delta_50_over_delta_c']:.4f}; "
      f"delta_u {r['delta_u'] * 1e6:.1f} um, constant rate {cr['delta_u'] * 1e6:.1f}")
# The middle step of the first hold, for the restart below.
h = g["holds"][0]
open("hold-step.txt", "w").write(str((round(h["start"] / dt) + round(h["end"] / dt)) // 2))
sys.exit(0 if ok else 1)
PY

step=$(cat hold-step.txt)
echo "check: a restart from a checkpoint in the middle of a hold (step $step)"
# Killed (SIGKILL) once that checkpoint is written, continued from it.
"$ldemfem" "${brittle[@]}" "${qs[@]}" --set "Output directory=cut" \
  --set "Output/Checkpoint interval=$step" &
pid=$!
while ! ls cut/checkpoint-*.h5 >/dev/null 2>&1 && kill -0 "$pid" 2>/dev/null; do
  sleep 0.01
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
[ -f cut/summary.json ] && fail "the run ended before it was killed"
mine=$(ls cut/checkpoint-*.h5 2>/dev/null | grep "checkpoint-0*$step.h5")
[ -n "$mine" ] || fail "no checkpoint at step $step"
for c in cut/checkpoint-*.h5; do
  [ "$c" = "$mine" ] || rm "$c"
done
"$ldemfem" --restart cut --quiet || fail "restart failed"
cmp -s brittle-qs/curve.csv cut/curve.csv || fail "curve.csv differs after the restart"
same_results brittle-qs cut || fail "results differ after the restart"

echo "check: the same run on 2 MPI ranks"
mpirun --allow-run-as-root --oversubscribe -np 2 "$ldemfem" "${brittle[@]}" "${qs[@]}" \
  --set "Output directory=ranks2" || fail "run on 2 ranks failed"
cmp -s brittle-qs/curve.csv ranks2/curve.csv || fail "curve.csv differs on 2 ranks"
same_results brittle-qs ranks2 || fail "results differ on 2 ranks"

echo "check: the hybrid (FE far field) holds its grip too"
hybrid=("${quiet[@]}" --set "Specimen/Width=0.1" --set "Specimen/Height=0.1"
  --set "Coupling/Enabled=true" --set "Coupling/Lattice height=0.05"
  --set "Coupling/Overlap width=0.01" --set "Coupling/Far field law=elastic" --set "Material/Characteristic length=0.2")
"$ldemfem" "${hybrid[@]}" --set "Output directory=hybrid-cr" || fail "hybrid constant-rate run failed"
"$ldemfem" "${hybrid[@]}" "${qs[@]}" --set "Output directory=hybrid-qs" || fail "hybrid quasi-static run failed"
"$python" - <<'PY' || fail "hybrid with the quasi-static control"
import json, sys
cr = json.load(open("hybrid-cr/summary.json"))["results"]
r = json.load(open("hybrid-qs/summary.json"))["results"]
rel = abs(r["energy_balance_error"]) / r["external_work"]
print(f"  {r['grip_holds']['count']} holds; sigma_p {r['sigma_p'] / 1e6:.4f} MPa (constant rate "
      f"{cr['sigma_p'] / 1e6:.4f}), delta_c {r['delta_c'] * 1e6:.2f} um ({cr['delta_c'] * 1e6:.2f}), "
      f"energy balance error {rel:.1e} of the external work")
ok = (r["grip_holds"]["count"] > 0 and abs(r["sigma_p"] / cr["sigma_p"] - 1) <= 0.005
      and abs(r["delta_c"] / cr["delta_c"] - 1) <= 0.02 and rel < 1e-5)
sys.exit(0 if ok else 1)
PY

if [ "$failures" -ne 0 ]; then
  echo "quasi_static_control: $failures failure(s)"
  exit 1
fi
echo "quasi_static_control: all checks passed"
