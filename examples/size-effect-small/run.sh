#!/usr/bin/env bash
# The small end of the paper's size-effect series (Sec. 4, Table 7): granite
# of Table 6, square specimens b = 0.05, 0.10, 0.20 m, 4 realizations each
# (Random seed 1..4), for two supports:
#   held-0     Grips/Held depth = 0       (the face nodes only, the default)
#   held-half  Grips/Held depth = 0.0025  (also the first row of centres)
# then prints, per support, the means beside Table 7
# (data/paper/table7_ldem_granite.csv) and draws the stress-displacement
# curves of all runs (compare.py).
#
#   bash run.sh [LDEMFEM] [OUTPUT_DIR] [extra ldemfem options ...]
#
# LDEMFEM defaults to ../../build/bin/ldemfem (relative to this directory),
# OUTPUT_DIR to ./output. Extra options go to every run, e.g.
#   bash run.sh ../../build/bin/ldemfem output-slow --set "Loading/Strain rate=0.25"
# A run whose summary.json exists is not run again (delete OUTPUT_DIR to
# start over).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"
ldemfem="${1:-../../build/bin/ldemfem}"
out="${2:-output}"
shift $(($# > 2 ? 2 : $#))
if [[ ! -x "$ldemfem" ]]; then
  echo "run.sh: no ldemfem executable at '$ldemfem' (build it, or pass its path)" >&2
  exit 1
fi

declare -A held_depth=([held-0]=0 [held-half]=0.0025)
for variant in held-0 held-half; do
  for b in 050 100 200; do
    start=$SECONDS
    for seed in 1 2 3 4; do
      dir="$out/$variant/b$b-seed$seed"
      [[ -f "$dir/summary.json" ]] && continue
      "$ldemfem" --quiet "granite-b$b.prm" \
        --set "Random seed=$seed" \
        --set "Grips/Held depth=${held_depth[$variant]}" \
        --set "Output directory=$dir" "$@"
    done
    echo "$variant b = 0.$b m: 4 runs in $((SECONDS - start)) s" >&2
  done
done

# The tables need only the standard library, the figure matplotlib: take the
# first python3 that has it (a pyenv python3 on PATH may not; Debian's
# python3-matplotlib is installed for /usr/bin/python3).
python=python3
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c "import matplotlib" 2>/dev/null; then
    python="$candidate"
    break
  fi
done
"$python" compare.py "$out" held-0 held-half
