#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The adaptive-thresholds benchmark of issue 7 (thesis 4.4, Figs. 4.14-4.16): one generated
# design paneled twice with `formwork panel --mode full`, once with its global thresholds
# (6 mm, 3 deg) and once with kink thresholds of 1 to 6 deg from visibility along two ground
# paths (eye height 1.7 m, a viewpoint every SPACING metres). Prints the visibility time
# (report.json sample_thresholds.visibility_seconds; target <= 30 s on 2 cores), the whole run,
# cost and panel-type counts of each. The whole process runs under /usr/bin/time.
#
# usage: [CASE=hypar|subd_roof] [SIZE=0.55] [SPACING=2] [MODE=full|single-discrete] [GROUND=-8]
#        bench/run_adaptive_paneling_bench.sh [BUILD_DIR] [VARIANTS]
#   VARIANTS: "global adaptive" (default), or one of them. MODE=single-discrete runs one
#   discrete step at the targets (the visibility computation is the same as in a full run).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:-$ROOT/build}
VARIANTS=${2:-global adaptive}
CASE=${CASE:-hypar}
SIZE=${SIZE:-0.55}
SPACING=${SPACING:-2}
MODE=${MODE:-full}
GROUND=${GROUND:--8}
PYTHON=${PYTHON:-/usr/bin/python3.11}
OUT=${OUT:-/tmp/formwork-adaptive-bench}
FORMWORK=$BUILD/bin/formwork
case_dir=$OUT/$CASE-$SIZE
mkdir -p "$case_dir"

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "load average before the runs: $(cut -d' ' -f1-3 /proc/loadavg)"
"$PYTHON" "$ROOT/scripts/make_panel_design.py" "$CASE" --panel-size "$SIZE" --out "$case_dir" --force > /dev/null
# The adaptive variant: the same design plus adaptive_thresholds. Ground paths at z = GROUND
# (-8: 2 m below the hypar's lowest point; 0 for subd_roof): along the front of the 60 x 40 m
# roofs (y = -26 m) and along one end (x = 36 m).
"$PYTHON" - "$case_dir/$CASE.json" "$case_dir/$CASE-adaptive.json" "$SPACING" "$GROUND" <<'PY'
import json, sys
design = json.load(open(sys.argv[1]))
ground = float(sys.argv[4])
design["adaptive_thresholds"] = {
    "kink_deg": {"visibility": [1, 6]},
    "visibility": {
        "ground_paths": [
            {"points": [[-36, -26, ground], [36, -26, ground]], "eye_height_m": 1.7},
            {"points": [[36, -20, ground], [36, 20, ground]], "eye_height_m": 1.7},
        ],
        "viewpoint_spacing_m": float(sys.argv[3]),
        "near_m": 10,
        "far_m": 50,
        "full_visibility": 0.5,
    },
}
json.dump(design, open(sys.argv[2], "w"), indent=2)
PY

for variant in $VARIANTS; do
  design=$case_dir/$CASE.json
  [ "$variant" = adaptive ] && design=$case_dir/$CASE-adaptive.json
  out=$case_dir/out-$variant-$MODE
  rm -rf "$out"
  /usr/bin/time -f "$CASE $SIZE m, $variant thresholds, mode $MODE: whole process %e s wall, %U s user, %M KB max RSS" \
    "$FORMWORK" panel "$design" --out "$out" --mode "$MODE" --no-render -q > /dev/null
  "$PYTHON" - "$out/report.json" "$variant" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
t = r["sample_thresholds"]
k = t["kink_deg"]
print(f"  {sys.argv[2]}: {r['panels']} panels, {r['samples']} samples, total {r['seconds']:.1f} s; "
      f"visibility {t['visibility_seconds']:.2f} s from {t['viewpoints']} viewpoints")
print(f"  kink thresholds {k['min']:.2f} to {k['max']:.2f} deg (mean {k['mean']:.2f}, {k['source']}); "
      f"{t['samples_met']} of {t['samples']} samples met ({t['samples_met_pct']:.1f}%)")
print(f"  cost {r['cost']:.1f} (molds {r['mold_cost']:.1f}, panels {r['panel_cost']:.1f}), {r['molds']} molds, "
      f"selected {r.get('selected')}, within thresholds {r['within_thresholds_pct']:.1f}%, max kink {r['max_kink_deg']:.2f} deg")
print("  by type: " + ", ".join(f"{t} {v['panels']} panels / {v['molds']} molds" for t, v in r["by_type"].items() if v["panels"]))
PY
done
