#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The paneling benchmark of issue 6: generated hyperbolic-paraboloid roofs (60 x 40 m, 6 m sag)
# of about 600, 2,000 and 8,000 panels (panel sizes 2, 1.1 and 0.55 m), glass costs, target
# thresholds (6 mm, 3 deg), `formwork panel --mode MODE`: seconds per discrete and continuous
# step, total, share of mold-segment pairs left after the 6D pruning, cost and panel-type
# counts, and the whole process under /usr/bin/time. Target on 2 cores: 8,000 panels in
# <= 15 minutes (the thesis: 430 minutes for 8,385 panels on a Core 2 Duo).
#
# usage: [CASE=hypar|torus|canopy|...] bench/run_paneling_bench.sh [BUILD_DIR] [SIZES] [MODE]
#   (defaults: hypar, build next to this dir, "2 1.1 0.55", full). CASE=torus: the torus
#   pavilion (R = 30 m, r = 12 m), 1,786 panels at 2 m and 7,144 at 1 m.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:-$ROOT/build}
SIZES=${2:-2 1.1 0.55}
MODE=${3:-full}
CASE=${CASE:-hypar}
PYTHON=${PYTHON:-/usr/bin/python3.11}
OUT=${OUT:-/tmp/formwork-paneling-bench}
FORMWORK=$BUILD/bin/formwork
mkdir -p "$OUT"

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "load average before the runs: $(cut -d' ' -f1-3 /proc/loadavg)"
for size in $SIZES; do
  case_dir=$OUT/$CASE-$size
  "$PYTHON" "$ROOT/scripts/make_panel_design.py" "$CASE" --panel-size "$size" --out "$case_dir" --force > /dev/null
  rm -rf "$case_dir/out-$MODE"
  /usr/bin/time -f "$CASE, panel size $size m, mode $MODE: whole process %e s wall, %U s user, %M KB max RSS" \
    "$FORMWORK" panel "$case_dir/$CASE.json" --out "$case_dir/out-$MODE" --mode "$MODE" --no-render -q > /dev/null
  "$PYTHON" - "$case_dir/out-$MODE/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
steps = r["steps"]
def mean(stage):
    s = [x["seconds"] for x in steps if x["stage"] == stage]
    return (sum(s) / len(s), len(s)) if s else (0.0, 0)
d, nd = mean("discrete")
c, nc = mean("continuous")
print(f"  {r['panels']} panels, {r['samples']} samples: total {r['seconds']:.1f} s; "
      f"discrete {d:.1f} s x {nd}, continuous {c:.1f} s x {nc}; pairs after pruning {100 * r['pruning_share']:.2f}%")
print(f"  cost {r['cost']:.1f} ({r['molds']} molds, {r['custom_molds']} custom), selected {r.get('selected')}, "
      f"within thresholds {r['within_thresholds_pct']:.1f}%, max divergence {r['max_divergence_mm']:.2f} mm, "
      f"max kink {r['max_kink_deg']:.2f} deg")
print("  by type: " + ", ".join(f"{t} {v['panels']} panels / {v['molds']} molds" for t, v in r["by_type"].items() if v["panels"]))
if "interleaved" in r:
    print(f"  interleaved iteration alone: cost {r['interleaved']['cost']:.1f}, within {r['interleaved']['within_thresholds_pct']:.1f}%")
PY
done
