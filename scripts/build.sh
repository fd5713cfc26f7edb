#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Configures and builds Formwork in build/ (or $FORMWORK_BUILD_DIR) with Ninja, on both cores.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FORMWORK_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DPython_EXECUTABLE=/usr/bin/python3.11 "$@"
cmake --build "$build" --parallel "${FORMWORK_JOBS:-2}"
