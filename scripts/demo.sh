#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One command from a fresh clone: install the Debian packages, build, and run the main job on
# the default data (the Stanford bunny from Debian's libcgal-demo): report on the mesh, list
# the plugins, and render the bunny to out/bunny00.png.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FORMWORK_BUILD_DIR:-$root/build}"
out="${FORMWORK_OUT_DIR:-$root/out}"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
mkdir -p "$out"
bunny="$build/data/meshes/bunny00.off"
echo "== formwork info $bunny"
"$build/bin/formwork" info "$bunny"
echo "== formwork plugins"
"$build/bin/formwork" plugins
echo "== formwork-gui --screenshot $out/bunny00.png"
rm -f "$out/bunny00.png"
xvfb-run -a -s '-screen 0 1280x800x24' "$build/bin/formwork-gui" "$bunny" \
  --screenshot "$out/bunny00.png"
echo "wrote $out/bunny00.png"
