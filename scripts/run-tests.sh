#!/usr/bin/env bash
# One command on a fresh Debian machine: install the dependencies, build
# (Release) and run the whole test suite with ctest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${LDEMFEM_BUILD_DIR:-$root/build}
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
cd "$build"
# ctest runs tests side by side; OpenMP threads that busy-wait would then
# starve each other (results do not depend on the thread count).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
ctest --output-on-failure --timeout 900 -j "${LDEMFEM_JOBS:-$(nproc)}"
