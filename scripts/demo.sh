#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One command from a fresh clone: install the Debian packages, build, and run the main job on
# the default data (meshes from Debian's libcgal-demo): report on the bunny, list the plugins,
# render the bunny to out/bunny00.png, and deform the fandisk (thesis Fig. 3.13: the normal
# curvature along a section doubled) into out/fandisk_bend.off with its report and a render, and
# straighten a fisheye photo (out/fisheye/corrected.png), panel a roof, and run the example
# scripts of resources/sessions/ into out/examples/ with a summary table.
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
fandisk="$build/data/meshes/fandisk.off"
echo "== formwork deform $fandisk (resources/constraints/fandisk_bend.json)"
"$build/bin/formwork" deform "$fandisk" --constraints "$root/resources/constraints/fandisk_bend.json" \
  --out "$out/fandisk_bend.off" --report "$out/fandisk_bend.json" --overwrite --quiet
xvfb-run -a -s '-screen 0 1280x800x24' "$build/bin/formwork-gui" "$out/fandisk_bend.off" \
  --screenshot "$out/fandisk_bend.png"
echo "wrote $out/fandisk_bend.off, $out/fandisk_bend.json and $out/fandisk_bend.png"
# Image deformation (thesis 3.5, Fig. 3.14): opencv-doc's building.jpg resampled through a known
# equidistant fisheye lens, then straightened along the images of 20 straight lines.
echo "== formwork image: fisheye correction of building.jpg (20 straightened lines)"
PYTHONPATH="$build/python" /usr/bin/python3.11 "$root/scripts/make_fisheye_case.py" "$out/fisheye"
"$build/bin/formwork" image "$out/fisheye/fisheye.png" --constraints "$out/fisheye/fisheye.json" \
  --out "$out/fisheye/corrected.png" --report "$out/fisheye/report.json" \
  --mesh "$out/fisheye/deformed.obj" --overwrite --quiet | sed -n 1,2p
echo "wrote $out/fisheye/fisheye.png (input), corrected.png, report.json and deformed.obj"
# Paneling (thesis chapter 4): a generated hyperbolic-paraboloid roof, 60 x 40 m, 651 panels.
echo "== formwork panel: hyperbolic-paraboloid roof (scripts/make_panel_design.py hypar)"
/usr/bin/python3.11 "$root/scripts/make_panel_design.py" hypar --out "$out/hypar" --force > /dev/null
xvfb-run -a -s '-screen 0 1280x800x24' "$build/bin/formwork" panel "$out/hypar/hypar.json" \
  --out "$out/hypar/result" --overwrite --quiet
echo "wrote $out/hypar/result/report.json, panels.obj, panels.png and mold_reuse.png"
# The example scripts of resources/sessions/ (vase rim length, fandisk bend, bunny curvature
# clamp, photo straightening, hypar paneling, a batch over meshes), each into its subfolder of
# out/examples/, with the summary table (also out/examples/summary.json and summary.md).
# Through `formwork run` (the embedded interpreter) when this build has it.
echo "== example scripts (resources/sessions/run_all.py) into $out/examples"
if "$build/bin/formwork" run --help > /dev/null 2>&1; then
  examples=("$build/bin/formwork" run "$root/resources/sessions/run_all.py" --formwork "$build/bin/formwork")
else
  examples=(env PYTHONPATH="$build/python" /usr/bin/python3.11 "$root/resources/sessions/run_all.py")
fi
xvfb-run -a -s '-screen 0 1280x800x24' "${examples[@]}" --out "$out/examples"
