#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""How far the one-sided clamp [-5, inf] (Fig. 3.23) gets fandisk's concave creases.

Runs `formwork.process_curvature` with {"filters": [{"type": "clamp", "min": -5}]} and the
options given, then prints sigma, the worst kappa2, how many of the originally concave vertices
(kappa2 < -5) are still below -5.5 (the issue's 10 % margin), how many others fell below -5.5,
and the bending budget: the integrated kappa2 (sum of barycentric area x kappa2) over the
concave vertices before and after, and the area a fillet at kappa2 = -5 would need to carry it.

Usage: curvature_fandisk_clamp.py PYTHON_DIR [--mesh FANDISK] [--tol EPS_F] [--iters N]
       [--reinit N] [--conformal K] [--curvature K] [--position K] [--scale S]
--scale multiplies the positions by S first: the bound -5 is in the model's length units.
"""
import argparse
import json
import sys
import time


def budget(name, kappa2, areas):
    concave = kappa2 < -5
    bent = kappa2 < -0.5
    integral = float(areas[bent] @ kappa2[bent])
    print(f"  {name}: {int(concave.sum())} vertices below -5 (area {areas[concave].sum():.4f}, "
          f"integral of kappa2 {float(areas[concave] @ kappa2[concave]):.4f}); over kappa2 < -0.5 "
          f"{integral:.4f}, which needs an area of {abs(integral) / 5:.4f} at kappa2 = -5 "
          f"({abs(integral) / 5 / areas.sum():.3f} of the surface)")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("python_dir")
    parser.add_argument("--mesh", default="build-curvproc/data/meshes/fandisk.off")
    parser.add_argument("--tol", type=float)
    parser.add_argument("--iters", type=int)
    parser.add_argument("--reinit", type=int)
    parser.add_argument("--conformal", type=float)
    parser.add_argument("--curvature", type=float)
    parser.add_argument("--position", type=float)
    parser.add_argument("--scale", type=float, default=1.0)
    args = parser.parse_args()
    sys.path.insert(0, args.python_dir)
    import numpy as np
    import formwork as fw

    mesh = fw.read_mesh(args.mesh)
    if args.scale != 1.0:
        mesh = fw.Mesh(np.asarray(mesh.vertices) * args.scale, np.asarray(mesh.faces))
    doc = {"filters": [{"type": "clamp", "min": -5.0}], "solver": {}, "weights": {}}
    for key, section, name in (("tol", "solver", "function_tolerance"), ("iters", "solver", "max_iterations"),
                               ("reinit", "solver", "reinitializations"), ("conformal", "weights", "conformal"),
                               ("curvature", "weights", "curvature"), ("position", "weights", "position")):
        if getattr(args, key) is not None:
            doc[section][name] = getattr(args, key)
    areas = np.asarray(fw.barycentric_vertex_areas(mesh))
    before = np.asarray(fw.curvature(mesh)["kappa2"])
    start = time.process_time()
    result, report = fw.process_curvature(mesh, doc)
    after = np.asarray(fw.curvature(result)["kappa2"])
    print(json.dumps(doc))
    print(f"  sigma {report['sigma']:.5f}, {report['iterations']} iterations, {report['solves']} solves "
          f"({report['kept_solves']} kept), termination {report['termination']}, final cost "
          f"{report['final_cost']:.6f}, {report['seconds']:.1f} s ({time.process_time() - start:.1f} s CPU)")
    still = (before < -5) & (after < -5.5)
    print(f"  worst kappa2 {before.min():.2f} before, {after.min():.2f} after; {int(still.sum())} of "
          f"{int((before < -5).sum())} concave vertices still below -5.5 (area {areas[still].sum():.4f}, median "
          f"kappa2 {np.median(after[still]) if still.any() else 0:.2f}), "
          f"{int(((before >= -5) & (after < -5.5)).sum())} new ones")
    budget("before", before, areas)
    budget("after (input areas, as sigma)", after, areas)


if __name__ == "__main__":
    main()
