#!/usr/bin/env bash
# Configure and build ldemfem (Release) into ./build (or $LDEMFEM_BUILD_DIR).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${LDEMFEM_BUILD_DIR:-$root/build}
jobs=${LDEMFEM_JOBS:-$(nproc)}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build" -j "$jobs"
