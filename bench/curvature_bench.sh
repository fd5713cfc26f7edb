#!/bin/sh
# SPDX-License-Identifier: MIT
# Curvature-domain processing on the full bunny00 (37,706 vertices) with its base fixed: clamp,
# cross-scale and enhance side by side (thesis Fig. 3.21, Table 3.1), and the one-sided clamp
# on fandisk (Fig. 3.23). Prints sigma, iterations, seconds and frozen (fixed vertices whose
# targets no solve can reach) per case and leaves the reports in $OUT.
# Usage: bench/curvature_bench.sh BUILD_DIR [OUT_DIR]
# SIGMA_TOLERANCE=0.001 in the environment adds the stopping rule on sigma to every case
# ("solver": {"sigma_tolerance": ...}, CurvatureProcessingSpec::sigma_tolerance);
# LINEAR_SOLVER=cholesky|sparsified_cg and CG_TOLERANCE=x set the solver's "linear_solver" and
# "sparsified_cg_tolerance" (docs/constraints.md). AT_THESIS_SIGMA=1 stops each bunny case at the
# sigma the thesis reports for it (Table 3.1: clamp .821, cross-scale .963, enhance .721) with
# "sigma_goal" (docs/curvature_filters.md), the timing at the thesis's quality; fandisk has no
# thesis value and runs as without it. Each case runs under /usr/bin/time; its wall, user and
# system seconds go to $OUT/CASE.time.
set -eu
BUILD=${1:?usage: curvature_bench.sh BUILD_DIR [OUT_DIR]}
OUT=${2:-$BUILD/curvature_bench}
FORMWORK=$BUILD/bin/formwork
MESHES=$BUILD/data/meshes
export FORMWORK_PLUGIN_PATH=$BUILD/lib/formwork/plugins
mkdir -p "$OUT"

# bunny00 stands on y = -0.493 (unit box): its base is the vertices below y = -0.47. The clamp
# interval +-30 is about the 90th percentile of |kappa| on bunny00 (the thesis gives none).
BASE='{"below_plane": {"point": [0, -0.47, 0], "normal": [0, 1, 0]}}'
KEYS=''
add_key() { KEYS="${KEYS:+$KEYS, }$1"; }
if [ -n "${SIGMA_TOLERANCE:-}" ]; then add_key "\"sigma_tolerance\": $SIGMA_TOLERANCE"; fi
if [ -n "${LINEAR_SOLVER:-}" ]; then add_key "\"linear_solver\": \"$LINEAR_SOLVER\""; fi
if [ -n "${CG_TOLERANCE:-}" ]; then add_key "\"sparsified_cg_tolerance\": $CG_TOLERANCE"; fi
# solver_object SIGMA_GOAL: the "solver" entry of a filters file (empty without keys)
solver_object() {
  keys=$KEYS
  if [ -n "${AT_THESIS_SIGMA:-}" ] && [ -n "$1" ]; then keys="${keys:+$keys, }\"sigma_goal\": $1"; fi
  if [ -n "$keys" ]; then printf ', "solver": {%s}' "$keys"; fi
}
SOLVER=$(solver_object '')
cat > "$OUT/bunny_clamp.json" <<JSON
{"fixed": [$BASE], "filters": [{"type": "clamp", "min": -30, "max": 30}]$(solver_object 0.821)}
JSON
cat > "$OUT/bunny_cross_scale.json" <<JSON
{"fixed": [$BASE], "filters": [{"type": "cross_scale", "radius": 4}]$(solver_object 0.963)}
JSON
cat > "$OUT/bunny_enhance.json" <<JSON
{"fixed": [$BASE], "filters": [{"type": "enhance", "amount": 0.5}]$(solver_object 0.721)}
JSON
cat > "$OUT/fandisk_clamp.json" <<JSON
{"filters": [{"type": "clamp", "min": -5}]$SOLVER}
JSON

run() {
  mesh=$1 case=$2
  /usr/bin/time -f "%e %U %S" -o "$OUT/$case.time" \
    "$FORMWORK" curvature "$MESHES/$mesh" --filters "$OUT/$case.json" --out "$OUT/$case.off" \
    --report "$OUT/$case.report.json" --overwrite --quiet
}
run bunny00.off bunny_cross_scale
run bunny00.off bunny_clamp
run bunny00.off bunny_enhance
run fandisk.off fandisk_clamp
python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
thesis = {"bunny_clamp": .821, "bunny_cross_scale": .963, "bunny_enhance": .721, "fandisk_clamp": None}
print(f"{'case':<20} {'sigma':>7} {'thesis':>7} {'iter':>5} {'solves':>6} {'seconds':>8} {'user':>7} {'system':>7} "
      f"{'frozen':>7} {'cg it':>6} {'exact':>5}  iterations per solve")
for case, t in thesis.items():
    r = json.load(open(f"{out}/{case}.report.json"))
    wall, user, system = (float(v) for v in open(f"{out}/{case}.time").read().split()[-3:])
    rounds = " ".join(f"{x['iterations']}{'' if x['kept'] else '(discarded)'}" for x in r.get("rounds", []))
    # conjugate-gradient iterations and exactly factorized steps, all solves (linear_solver)
    cg = sum(sum(x.get("linear_iterations", [])) for x in r.get("rounds", []))
    exact = sum(x.get("factorizations", 0) for x in r.get("rounds", []))
    print(f"{case:<20} {r['sigma']:7.3f} {t if t else '-':>7} {r['iterations']:5d} {r['solves']:6d} {wall:8.1f} "
          f"{user:7.1f} {system:7.1f} {r['layers'][0].get('frozen', 0):7d} {cg:6d} {exact:5d}  {rounds}")
PY
