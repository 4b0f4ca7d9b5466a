#!/usr/bin/env bash
# Checkpoint/restart (ldemfem --restart DIR): the default 10x10x1 granite
# specimen run to failure with a checkpoint every 1000 steps is killed
# (SIGKILL) at a random moment after its first checkpoint, then continued.
# Expected: curve.csv, the "results" of summary.json, fields.pvd and every
# field file are bit for bit those of a run that never stopped. A run sent
# SIGTERM writes a checkpoint, says so and exits non-zero; its restart gives
# the same curve.csv. Then the
# refusals, each with one line on standard error and the files of the run
# untouched: a checkpoint with a flipped byte, a truncated one, other
# parameters, a directory without checkpoint.
#
# Usage: bash restart_kill.sh <path-to-ldemfem> <scratch-dir>
source "$(dirname "${BASH_SOURCE[0]}")/../support/run_test_common.sh"

opts=(--quiet --set "Output/Checkpoint interval=1000" --set "Output/Plots=false"
  --set "Output/Field interval=2e-5")

echo "check: the uninterrupted run"
"$ldemfem" "${opts[@]}" --set "Output directory=reference" || fail "reference run failed"

echo "check: a run killed at a random moment"
killed=false
for attempt in 1 2 3; do
  rm -rf cut
  "$ldemfem" "${opts[@]}" --set "Output directory=cut" &
  pid=$!
  while ! ls cut/checkpoint-*.h5 >/dev/null 2>&1 && kill -0 "$pid" 2>/dev/null; do
    sleep 0.01
  done
  delay=$(printf "0.%03d" $((attempt < 3 ? RANDOM % (400 / attempt) : 0)))
  sleep "$delay"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  if [ ! -f cut/summary.json ] && ls cut/checkpoint-*.h5 >/dev/null 2>&1; then
    killed=true
    echo "  killed after ${delay} s past the first checkpoint, at row $(($(wc -l <cut/curve.csv) - 1)) of curve.csv;" \
      "checkpoints: $(cd cut && ls checkpoint-*.h5 | tr '\n' ' ')"
    break
  fi
  echo "  attempt $attempt: the run ended before the kill; again, sooner"
done
$killed || fail "could not kill the run between its first checkpoint and its end"
cp -r cut cut-copy

echo "check: the restart gives the same files"
"$ldemfem" --restart cut --quiet || fail "restart failed (exit $?)"
cmp -s reference/curve.csv cut/curve.csv || fail "curve.csv differs"
same_results reference cut || fail "results of summary.json differ"
cmp -s reference/fields.pvd cut/fields.pvd || fail "fields.pvd differs"
n_fields=0
for f in reference/fields/*.vtu; do
  n_fields=$((n_fields + 1))
  cmp -s "$f" "cut/fields/$(basename "$f")" || fail "$(basename "$f") differs"
done
[ "$(ls cut/fields | wc -l)" -eq "$n_fields" ] || fail "other number of field files"
echo "  curve.csv ($(wc -l <cut/curve.csv) lines), fields.pvd and $n_fields field files compared"

echo "check: SIGTERM writes a checkpoint and stops; the restart gives the same files"
terminate_and_restart term 2500 "${opts[@]}" --set "Output directory=term"
cmp -s reference/curve.csv term/curve.csv || fail "curve.csv differs after SIGTERM and restart"
cmp -s reference/fields.pvd term/fields.pvd || fail "fields.pvd differs after SIGTERM and restart"

# expect_refused DESCRIPTION TEXT DIR [ARGS...]: ldemfem --restart DIR ARGS
# fails with one line containing TEXT and leaves the files of DIR as they were.
expect_refused() {
  local description=$1 text=$2 dir=$3
  shift 3
  echo "check: refused: $description"
  (cd "$dir" && find . -type f -exec md5sum {} + | sort) >before.md5
  "$ldemfem" --restart "$dir" "$@" >stdout.txt 2>stderr.txt
  local status=$?
  echo "  exit $status, stderr: $(cat stderr.txt)"
  [ "$status" -ne 0 ] || fail "exit status 0"
  [ "$(wc -l <stderr.txt)" -eq 1 ] || fail "not one line on stderr"
  grep -qF -- "$text" stderr.txt || fail "stderr does not contain '$text'"
  (cd "$dir" && find . -type f -exec md5sum {} + | sort) >after.md5
  cmp -s before.md5 after.md5 || fail "files of $dir changed"
}

newest=$(ls cut-copy/checkpoint-*.h5 | tail -1)
cp -r cut-copy flipped
f=flipped/$(basename "$newest")
size=$(stat -c %s "$f")
offset=$((size * 6 / 10))
byte=$(od -An -tu1 -j "$offset" -N1 "$f" | tr -d ' ')
printf "$(printf '\\%03o' $(((byte + 1) % 256)))" | dd of="$f" bs=1 seek="$offset" conv=notrunc status=none
expect_refused "a flipped byte" "is corrupt" flipped
grep -qF "$(basename "$newest")" stderr.txt || fail "message does not name the checkpoint"

cp -r cut-copy truncated
truncate -s $((size / 2)) "truncated/$(basename "$newest")"
expect_refused "a truncated checkpoint" "$(basename "$newest")" truncated
grep -qE "corrupt|truncated" stderr.txt || fail "message does not say corrupt or truncated"

expect_refused "other parameters" "was made with other parameters (Material/Density = 2700 (now 2500))" \
  cut-copy --set "Material/Density=2500"

mkdir -p empty && cp cut-copy/parameters.prm empty/
expect_refused "no checkpoint" "no checkpoint" empty

if [ "$failures" -ne 0 ]; then
  echo "restart_kill: $failures failure(s)"
  exit 1
fi
echo "restart_kill: all checks passed"
