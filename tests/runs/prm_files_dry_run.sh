#!/usr/bin/env bash
# Every parameter file shipped in prms/ and examples/ must stay valid: each is
# read and its model built with --dry-run (every example stays runnable), into a scratch
# directory so that no example output is touched.
set -euo pipefail
ldemfem=$1
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"
n=0
while IFS= read -r -d '' file; do
  name=$(echo "$file" | tr '/' '_')
  "$ldemfem" --dry-run --quiet "$file" --set "Output directory=$scratch/$name"
  echo "dry run OK: $file"
  n=$((n + 1))
done < <(git ls-files -z 'prms/*.prm' 'examples/*.prm' 2>/dev/null ||
         find prms examples -name '*.prm' -not -path '*/output/*' -print0)
test "$n" -gt 0
echo "$n parameter files: OK"
