#!/usr/bin/env bash
# Installs the Debian packages ldemfem needs to build, test and plot.
# Idempotent: packages already present are left as they are.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libdeal.ii-dev
  libeigen3-dev
  libhdf5-dev
  libgtest-dev libbenchmark-dev
  librandom123-dev
  nlohmann-json3-dev libcli11-dev
  openmpi-bin libopenmpi-dev
  python3 python3-matplotlib python3-h5py python3-numpy
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
