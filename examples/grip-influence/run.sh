#!/usr/bin/env bash
# How the grips move the bounds of s (issue 21 item 3): the paper's granite
# series (prms/size-effect.prm: Table 6, quasi-static control) at b = 0.05 to
# 0.75 m, 2 seeds, once per grip variant, each a study over variants
# (Study/Vary) that writes its bounds.csv; then bounds.py puts them in one
# table and figure (bounds.md, bounds.png).
#
#   bash examples/grip-influence/run.sh [path/to/ldemfem]
#
# Variants: clamped faces (Grips/Lateral restraint = true), frictionless
# platens (false, the default), the paper group's grip (lower: the lower face
# clamped, the upper one sliding), and rotating platens glued to the faces
# (Grips/Type = rotating with clamped faces: van Vliet's hinged platens). The
# sizes end at 0.75 m: every variant is brittle by the curve there, so the
# larger sizes of the paper's series do not move the bounds. Resumable: a
# finished run is never redone (about an hour of one core in all).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
ldemfem=${1:-$root/build/bin/ldemfem}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
series=(--set "Study/Sizes=0.05, 0.075, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.75"
  --set "Study/Realizations=2" --quiet)

"$ldemfem" "$root/prms/size-effect.prm" "${series[@]}" \
  --set "Output directory=$here/runs/restraint" \
  --set "Study/Vary=Grips/Lateral restraint" --set "Study/Values=true; false; lower"
"$ldemfem" "$root/prms/size-effect.prm" "${series[@]}" \
  --set "Output directory=$here/runs/rotating" --set "Grips/Lateral restraint=true" \
  --set "Study/Vary=Grips/Type" --set "Study/Values=rotating"
python3 "$here/bounds.py"
