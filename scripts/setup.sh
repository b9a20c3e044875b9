#!/usr/bin/env bash
# Installs the Debian packages rockdem needs (only those missing) and builds
# it in Release in ./build. Safe to run again: it only does what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake make g++ pkg-config libtomlplusplus-dev libcli11-dev libfmt-dev libeigen3-dev
          libgtest-dev libbenchmark-dev python3 python3-matplotlib python3-numpy
          python3-scipy   # its k-d tree: the local shear strain of deformation.png
          clang libclang-rt-14-dev pybind11-dev python3-dev python3-pytest
          clang-format clang-tidy   # scripts/lint.sh
          chromium python3-vtk9   # the suite opens report.html and reads the VTK files with them
          libopenmpi-dev openmpi-bin)  # mpirun rockdem ... (docs/cluster.md)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "rockdem: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get install -y --no-install-recommends "${missing[@]}" ||
    { $sudo apt-get update && $sudo apt-get install -y --no-install-recommends "${missing[@]}"; }
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
