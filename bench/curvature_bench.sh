#!/bin/sh
# SPDX-License-Identifier: MIT
# Curvature-domain processing on the full bunny00 (37,706 vertices) with its base fixed: clamp,
# cross-scale and enhance side by side (thesis Fig. 3.21, Table 3.1), and the one-sided clamp
# on fandisk (Fig. 3.23). Prints sigma, iterations, seconds and frozen (fixed vertices whose
# targets no solve can reach) per case and leaves the reports in $OUT.
# Usage: bench/curvature_bench.sh BUILD_DIR [OUT_DIR]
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
cat > "$OUT/bunny_clamp.json" <<JSON
{"fixed": [$BASE], "filters": [{"type": "clamp", "min": -30, "max": 30}]}
JSON
cat > "$OUT/bunny_cross_scale.json" <<JSON
{"fixed": [$BASE], "filters": [{"type": "cross_scale", "radius": 4}]}
JSON
cat > "$OUT/bunny_enhance.json" <<JSON
{"fixed": [$BASE], "filters": [{"type": "enhance", "amount": 0.5}]}
JSON
cat > "$OUT/fandisk_clamp.json" <<JSON
{"filters": [{"type": "clamp", "min": -5}]}
JSON

run() {
  mesh=$1 case=$2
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
print(f"{'case':<20} {'sigma':>7} {'thesis':>7} {'iter':>5} {'solves':>6} {'seconds':>8} {'frozen':>7}")
for case, t in thesis.items():
    r = json.load(open(f"{out}/{case}.report.json"))
    print(f"{case:<20} {r['sigma']:7.3f} {t if t else '-':>7} {r['iterations']:5d} {r['solves']:6d} {r['seconds']:8.1f} "
          f"{r['layers'][0].get('frozen', 0):7d}")
PY
