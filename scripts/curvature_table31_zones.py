#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Where a Table 3.1 row of the tests' surface of revolution misses its targets.

The model is the one of tests/curvature_processing (r(z) = 1 + 0.3 cos(pi z), z in [-0.5, 2.5],
24 bands, 32 segments, weak soft positions). For each row asked for, the reconstruction runs as
`formwork curvature --filters` would, and the remaining error of sigma (3.23),
sum_i A_vi |kappa-hat_i - kappa'_i|^2, is split by zone and divided by the whole initial error,
so that the zones' shares add up to 1 - sigma. Per ring: mean original, target and achieved
curvatures and the ring's share.

Usage: curvature_table31_zones.py PYTHON_DIR [ROW ...] [--weights JSON] [--rings]
ROW is one of k1x2 (kappa1 -> 2 kappa1), k1to2, k2to0, k12to1.5, negate2 (default: all).
--weights takes the "weights" object of a filters file, e.g. '{"conformal": 3}'.
"""
import argparse
import json
import math
import sys

ROWS = {
    "k1x2": ("kappa1 -> 2 kappa1", 0.950, [{"type": "scale", "kappa1": 2}]),
    "k1to2": ("kappa1 -> 2", 0.944, [{"type": "constant", "kappa1": 2}]),
    "k2to0": ("kappa2 -> 0", 0.858, [{"type": "constant", "kappa2": 0}]),
    "k12to1.5": ("kappa1,2 -> 1.5", 0.999, [{"type": "constant", "value": 1.5}]),
    "negate2": ("kappa2 -> -kappa2", 0.988, [{"type": "negate", "kappa2": True}]),
}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("python_dir")
    parser.add_argument("rows", nargs="*", default=list(ROWS))
    parser.add_argument("--weights", default=None)
    parser.add_argument("--rings", action="store_true")
    args = parser.parse_args()
    sys.path.insert(0, args.python_dir)
    import numpy as np
    import formwork as fw

    mesh = fw.surface_of_revolution(lambda z: 1.0 + 0.3 * math.cos(math.pi * z), -0.5, 2.5, 24, 32)
    z = np.array(mesh.vertices)[:, 2]
    areas = np.asarray(fw.barycentric_vertex_areas(mesh))
    original = fw.curvature(mesh)
    k1, k2 = np.asarray(original["kappa1"]), np.asarray(original["kappa2"])
    boundary = (np.abs(z + 0.5) < 1e-9) | (np.abs(z - 2.5) < 1e-9)
    bulges = ((np.abs(z) < 0.3) | (np.abs(z - 2) < 0.3)) & ~boundary
    neck = np.abs(z - 1) < 0.3
    zones = {"boundary rings (z = -0.5, 2.5)": boundary,
             "bulges (|z|, |z - 2| < 0.3)": bulges,
             "neck (|z - 1| < 0.3)": neck,
             "between (cylinder-like)": ~(boundary | bulges | neck)}
    for key in args.rows:
        name, thesis, filters = ROWS[key]
        doc = {"filters": filters}
        if args.weights:
            doc["weights"] = json.loads(args.weights)
        target = fw.curvature_targets(mesh, doc)[0]
        t1, t2 = np.asarray(target["kappa1"]), np.asarray(target["kappa2"])
        result, report = fw.process_curvature(mesh, doc)
        achieved = fw.curvature(result)
        a1, a2 = np.asarray(achieved["kappa1"]), np.asarray(achieved["kappa2"])
        remaining = areas * ((t1 - a1) ** 2 + (t2 - a2) ** 2)
        initial = areas * ((t1 - k1) ** 2 + (t2 - k2) ** 2)
        total = initial.sum()
        print(f"{name}: sigma {report['sigma']:.3f} (thesis {thesis}), {report['iterations']} iterations, "
              f"{report['solves']} solves ({report['kept_solves']} kept), {report['seconds']:.1f} s")
        for zone, m in zones.items():
            print(f"  {zone:32} missing {remaining[m].sum() / total:.3f} of 1 - sigma "
                  f"{remaining.sum() / total:.3f}; initial share {initial[m].sum() / total:.3f}")
        if args.rings:
            print("      z | original k1 k2 | target k1 k2 | achieved k1 k2 | share")
            for ring in np.unique(np.round(z, 6)):
                m = np.abs(z - ring) < 1e-6
                print(f"  {ring:5.2f} | {k1[m].mean():6.2f} {k2[m].mean():6.2f} | {t1[m].mean():6.2f} "
                      f"{t2[m].mean():6.2f} | {a1[m].mean():6.2f} {a2[m].mean():6.2f} | "
                      f"{remaining[m].sum() / total:.4f}")


if __name__ == "__main__":
    main()
