# Sourced by the tests/runs/*.sh scripts that collect failures: the common
# prologue. Expects the script's arguments <path-to-ldemfem> <scratch-dir>;
# sets $ldemfem (absolute), $scratch (emptied and made the working
# directory), one OpenMP thread, $failures and fail(), and $python (a
# python3 that can import json).
set -u
ldemfem=$(realpath "$1")
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"
cd "$scratch" || exit 1
export OMP_NUM_THREADS=1

failures=0
fail() {
  echo "  FAIL: $*"
  failures=$((failures + 1))
}

python=python3
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c "import json" 2>/dev/null; then
    python=$candidate
    break
  fi
done
