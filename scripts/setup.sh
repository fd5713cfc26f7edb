#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs every Debian 12 package Formwork needs to build, test and run its demos.
# Run as root (or through sudo). Idempotent: packages already present are skipped by apt.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # engine
  libeigen3-dev libopenmesh-dev libcgal-dev libceres-dev libsuitesparse-dev
  libflann-dev liblz4-dev libosd-dev libtbb-dev libstb-dev libpng-dev
  nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  # CHOLMOD's supernodal factorization is about 2x faster with OpenBLAS than with ATLAS
  libopenblas0-pthread
  # the command-line tool's allocator: building a problem allocates and frees every residual
  # block's cost function, where glibc's malloc spends a tenth of an image solve's CPU
  libjemalloc-dev
  # tests and benchmarks
  libgtest-dev libbenchmark-dev
  # GUI and headless rendering
  qtbase5-dev libvtk9-dev libvtk9-qt-dev xvfb xauth
  # Python module and its tests (Debian's python3.11, numpy 1.24, pytest)
  pybind11-dev python3-dev python3-numpy python3-pytest python3-venv
  # real test data: meshes (libcgal-demo) and photos (opencv-doc)
  libcgal-demo opencv-doc
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    exec sudo -E bash "$0" "$@"
  fi
  echo "setup: must run as root to install: ${missing[*]}" >&2
  exit 1
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "setup: done"
