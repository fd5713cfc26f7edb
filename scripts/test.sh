#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One command from a fresh clone: install the Debian packages, build, run the whole test suite
# (C++ tests, pytest, the GUI smoke tests under Xvfb).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FORMWORK_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
ctest --test-dir "$build" --output-on-failure --parallel "${FORMWORK_JOBS:-2}" --timeout 600
