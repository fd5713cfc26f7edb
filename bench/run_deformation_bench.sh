#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The deformation benchmark of issue 3, in one go, with the numbers BENCHMARKS.md quotes:
#   (1) fandisk curve bending: normal curvature along the section z = 0.1 doubled (thesis
#       Fig. 3.13, resources/constraints/fandisk_bend.json); target <= 1 s;
#   (2) bunny00 handle drag (lowest 10% by z fixed, highest 5% moved +x by 15% of the bbox
#       diagonal, k_conf = k_areal = 1) side by side with libigl's ARAP (precompute + 10
#       iterations) on the same vertex sets; target <= 2x libigl's total;
#   (3) the same drag on bunny00 after one Loop subdivision (~151k vertices); target <= 10 s.
# The peer's result is scored with formwork's energy (bench/deformation_energy_at), so the
# drags can be compared at equal quality: bench/equal_quality.py prints the first iteration
# whose cost is at or below it, with the solve time up to there next to ARAP's time.
# For each formwork run: the per-iteration split (evaluate / assemble / factor) from the
# report, and the whole process under /usr/bin/time (mesh I/O, plugin loading, problem set-up).
#
# usage: bench/run_deformation_bench.sh [BUILD_DIR]   (default: build-perf next to this dir)
# env:   PYTHON (default /usr/bin/python3.11), PEER_PYTHON (a venv with PyPI libigl, default
#        /tmp/bench-venv/bin/python), OUT (scratch directory, default /tmp/formwork-bench)
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:-$ROOT/build-perf}
PYTHON=${PYTHON:-/usr/bin/python3.11}
PEER_PYTHON=${PEER_PYTHON:-/tmp/bench-venv/bin/python}
OUT=${OUT:-/tmp/formwork-bench}
MESHES=$BUILD/data/meshes
FORMWORK=$BUILD/bin/formwork
TIME_FORMAT="whole process: %e s wall, %U s user, %S s system, %M KB max RSS"
mkdir -p "$OUT"

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "load average before the runs: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "BLAS: $(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3)"
echo

deform() {  # label mesh constraints
  local label=$1 mesh=$2 constraints=$3
  /usr/bin/time -f "$TIME_FORMAT" "$FORMWORK" deform "$mesh" -c "$constraints" \
    -o "$OUT/$label.off" --overwrite --report "$OUT/$label.report.json" > /dev/null
  "$PYTHON" "$ROOT/bench/summarize_report.py" "$OUT/$label.report.json" "$label"
  echo
}

peer() {  # mesh prefix constraints label: ARAP's run, its result scored with formwork's energy,
          # and formwork's iteration and solve time at that quality (from the label's report)
  if [[ -x $PEER_PYTHON ]]; then
    /usr/bin/time -f "libigl $TIME_FORMAT" "$PEER_PYTHON" "$ROOT/bench/peer_igl_arap.py" "$1" "$2" \
      "$2.arap.off" 2>&1 | tee "$2.peer.txt"
    echo "formwork's energy at libigl's result (compare with the cost column above):"
    "$BUILD/bin/deformation_energy_at" "$1" "$3" "$2.arap.off" | tee "$2.arap_energy.txt"
    "$PYTHON" "$ROOT/bench/equal_quality.py" "$OUT/$4.report.json" "$2.arap_energy.txt" \
      "$2.peer.txt" "$4"
  else
    echo "libigl peer skipped: no $PEER_PYTHON (python3.11 -m venv /tmp/bench-venv &&" \
         "/tmp/bench-venv/bin/pip install libigl numpy)"
  fi
  echo
}

echo "### (1) fandisk: normal curvature along a plane section x 2 (target <= 1 s)"
deform fandisk_bend "$MESHES/fandisk.off" "$ROOT/resources/constraints/fandisk_bend.json"

echo "### (2) bunny00 handle drag (target <= 2x libigl ARAP total)"
"$PYTHON" "$ROOT/bench/handle_drag_setup.py" "$MESHES/bunny00.off" "$OUT/bunny00_drag"
deform bunny00_drag "$MESHES/bunny00.off" "$OUT/bunny00_drag.json"
peer "$MESHES/bunny00.off" "$OUT/bunny00_drag" "$OUT/bunny00_drag.json" bunny00_drag

echo "### (3) Loop-subdivided bunny handle drag (target <= 10 s)"
if [[ ! -f $OUT/bunny00_loop1.off ]]; then
  "$BUILD/bin/loop_subdivide" "$MESHES/bunny00.off" "$OUT/bunny00_loop1.off" 1
fi
"$PYTHON" "$ROOT/bench/handle_drag_setup.py" "$OUT/bunny00_loop1.off" "$OUT/bunny00_loop1_drag"
deform bunny00_loop1_drag "$OUT/bunny00_loop1.off" "$OUT/bunny00_loop1_drag.json"
peer "$OUT/bunny00_loop1.off" "$OUT/bunny00_loop1_drag" "$OUT/bunny00_loop1_drag.json" \
  bunny00_loop1_drag
