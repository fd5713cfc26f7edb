#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The image deformation benchmark of issue 5: fisheye correction of a 1000-pixel photo with
# about 10k mesh vertices and 20 straightened curves; total time split into triangulation,
# solve and rendering (from the report), and the whole process under /usr/bin/time.
# Target on 2 cores: <= 0.5 s total.
#
# usage: bench/run_image_bench.sh [BUILD_DIR] [RUNS]   (default: build next to this dir, 5 runs)
# The case is written with the Python module of MODULE_BUILD (default BUILD_DIR), for a build
# directory configured without Python; REUSE_CASE=1 keeps a case already in OUT (back-to-back
# comparisons of two engine libraries through LD_LIBRARY_PATH, which must not reach Python).
# START=rest solves the same case from the photo's mesh instead of the straight-line start
# (image_straight_start.h), through "solver": {"straight_line_start": false} in a copy of the
# constraints file, for before/after comparisons with one binary.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:-$ROOT/build}
RUNS=${2:-5}
PYTHON=${PYTHON:-/usr/bin/python3.11}
OUT=${OUT:-/tmp/formwork-image-bench}
FORMWORK=$BUILD/bin/formwork
mkdir -p "$OUT"

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "load average before the runs: $(cut -d' ' -f1-3 /proc/loadavg)"
if [[ -n "${REUSE_CASE:-}" && -f "$OUT/fisheye.json" && -f "$OUT/fisheye.png" ]]; then
  echo "reusing the case in $OUT"
else
  PYTHONPATH=${MODULE_BUILD:-$BUILD}/python "$PYTHON" "$ROOT/scripts/make_fisheye_case.py" "$OUT" "${MAX_EDGE_PX:-20}"
fi
CONSTRAINTS=$OUT/fisheye.json
if [[ "${START:-}" == rest ]]; then
  CONSTRAINTS=$OUT/fisheye_from_rest.json
  "$PYTHON" - "$OUT/fisheye.json" "$CONSTRAINTS" <<'PY'
import json, sys
case = json.load(open(sys.argv[1]))
case.setdefault("solver", {})["straight_line_start"] = False
json.dump(case, open(sys.argv[2], "w"))
PY
fi
echo "constraints: $CONSTRAINTS"
for run in $(seq 1 "$RUNS"); do
  /usr/bin/time -f "run $run whole process: %e s wall, %U s user, %S s sys, %M KB max RSS" \
    "$FORMWORK" image "$OUT/fisheye.png" -c "$CONSTRAINTS" -o "$OUT/corrected.png" \
    --report "$OUT/report.json" --overwrite -q > /dev/null
  "$PYTHON" - "$OUT/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
t = r["timings"]
straight = [c for c in r["constraints"] if c["type"] == "straight"]
print(f"  vertices {r['mesh']['vertices']}, iterations {r['iterations']} ({r['termination']}); "
      f"triangulate {t['triangulate_seconds']:.3f} s, solve {t['solve_seconds']:.3f} s, "
      f"render {t['render_seconds']:.3f} s, total {t['total_seconds']:.3f} s (Gauss-Newton "
      f"{r['seconds']:.3f} s of the solve, straight-line start "
      f"{t.get('start_seconds', 0):.3f} s, {'used' if r.get('straight_line_start') else 'not used'}); "
      f"steps {[round(i['step_size'], 3) for i in r['iterations_report'][1:]]}; "
      f"worst line rms {max(c['rms_deviation_px'] for c in straight):.3f} px, "
      f"max {max(c['max_deviation_px'] for c in straight):.3f} px")
PY
done
