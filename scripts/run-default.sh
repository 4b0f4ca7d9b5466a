#!/usr/bin/env bash
# One command on a fresh Debian machine: install the dependencies, build
# (Release) and run the embedded default case (the paper's granite, b = 0.05 m)
# into ./ldemfem-output/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
"${LDEMFEM_BUILD_DIR:-$root/build}/bin/ldemfem" "$@"
