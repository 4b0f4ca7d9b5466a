# Sourced by the tests/runs/*.sh scripts that collect failures: the common
# prologue. Expects the script's arguments <path-to-ldemfem> <scratch-dir>;
# sets $ldemfem (absolute), $support (this folder, exported), $scratch
# (emptied and made the working directory), one OpenMP thread, $failures and
# fail(), python_with and $python (a python3 that can import json); then the checks
# several scripts share: terminate_and_restart, same_results, restart_older.
set -u
ldemfem=$(realpath "$1")
# This folder (tests/support), for the scripts' shared Python helpers.
support=$(realpath "$(dirname "${BASH_SOURCE[0]}")")
export support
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

# python_with MODULE: the first of python3 and /usr/bin/python3 that can
# import MODULE, or nothing.
python_with() {
  local candidate
  for candidate in python3 /usr/bin/python3; do
    if "$candidate" -c "import $1" 2>/dev/null; then
      echo "$candidate"
      return
    fi
  done
}

python=$(python_with json)
python=${python:-python3}

# terminate_and_restart DIR ROWS ARGS...: run "$ldemfem" ARGS (writing into
# DIR) in the background, send it SIGTERM once DIR/curve.csv has ROWS lines,
# check that it exits non-zero with the one-line message naming its
# checkpoint and writes no summary.json, then continue it with --restart.
terminate_and_restart() {
  local dir=$1 rows=$2
  shift 2
  "$ldemfem" "$@" 2>"$dir-stderr.txt" &
  local pid=$!
  while { [ ! -f "$dir/curve.csv" ] || [ "$(wc -l <"$dir/curve.csv")" -lt "$rows" ]; } &&
    kill -0 "$pid" 2>/dev/null; do
    sleep 0.01
  done
  kill -TERM "$pid"
  wait "$pid"
  local status=$?
  echo "  exit $status, stderr: $(cat "$dir-stderr.txt")"
  [ "$status" -ne 0 ] || fail "a terminated run exited with 0"
  grep -q "terminated (SIGTERM) at step [0-9]*: checkpoint $dir/checkpoint-[0-9]*.h5 written; continue with ldemfem --restart $dir" \
    "$dir-stderr.txt" || fail "no message naming the checkpoint"
  [ -f "$dir/summary.json" ] && fail "a terminated run wrote summary.json"
  "$ldemfem" --restart "$dir" --quiet || fail "restart after SIGTERM failed"
}

# same_results A B: the "results" of A/summary.json and B/summary.json are
# identical (printed with their sigma_p).
same_results() {
  "$python" - "$1" "$2" <<'PY'
import json, sys
a = json.load(open(sys.argv[1] + "/summary.json"))["results"]
b = json.load(open(sys.argv[2] + "/summary.json"))["results"]
same = json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
print("  results of %s and %s: %d keys, %s; sigma_p %r / %r"
      % (sys.argv[1], sys.argv[2], len(a), "identical" if same else "DIFFERENT",
         a["sigma_p"], b["sigma_p"]))
sys.exit(0 if same else 1)
PY
}

# restart_older RUN COPY [MPIRUN...]: copy RUN to COPY, delete its newest
# checkpoint and continue it (under MPIRUN if given).
restart_older() {
  local run=$1 copy=$2
  shift 2
  cp -r "$run" "$copy"
  local newest
  newest=$(ls "$copy"/checkpoint-*.h5 | tail -1)
  rm "$newest"
  echo "  $copy: newest $(basename "$newest") deleted, continuing from" \
    "$(basename "$(ls "$copy"/checkpoint-*.h5 | tail -1)")"
  "$@" "$ldemfem" --restart "$copy" --quiet || fail "restart of $copy failed"
}
