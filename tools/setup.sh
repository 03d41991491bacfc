#!/usr/bin/env bash
# One-step set-up on a fresh Debian 12 machine: install the Debian packages the build needs, then configure
# and build thicket (CMake, Release) into build/. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(build-essential cmake ninja-build git pkg-config
  libtbb-dev libeigen3-dev libsuitesparse-dev libopenblas-dev libhdf5-dev
  libgtest-dev libbenchmark-dev libtomlplusplus-dev libcli11-dev
  python3-h5py python3-numpy python3-matplotlib python3-pytest hdf5-tools python3-mdanalysis)
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
