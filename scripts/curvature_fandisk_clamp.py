#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""How far the one-sided clamp [-5, inf] (Fig. 3.23) gets fandisk's concave creases.

Runs `formwork.process_curvature` with {"filters": [{"type": "clamp", "min": -5}]} and the
options given, then prints sigma, the worst kappa2, how many of the originally concave vertices
(kappa2 < -5) are still below -5.5 (the issue's 10 % margin), how many others fell below -5.5,
and the bending budget: the integrated kappa2 (sum of barycentric area x kappa2) over the
concave vertices before and after, and the area a fillet at kappa2 = -5 would need to carry it.

Usage: curvature_fandisk_clamp.py PYTHON_DIR [--mesh FANDISK] [--tol EPS_F] [--iters N]
       [--reinit N] [--conformal K] [--curvature K] [--position K] [--scale S] [--as-bound]
       [--reach R] [--out MESH]
--scale multiplies the positions by S first: the bound -5 is in the model's length units.
--as-bound makes the clamp a bound ({"as_bound": true}): a curvature above -5 may bend down to
-5 instead of being held at its original value; --reach R limits that freedom to vertices within
R average one-ring radii of a clamped one. Then the fillet measures are printed too: by
rings from the originally concave vertices, the vertices with kappa2 in [-5.5, -1] and their
integrated kappa2, and how far the curvatures of vertices farther out moved.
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
    parser.add_argument("--as-bound", action="store_true")
    parser.add_argument("--reach", type=float)
    parser.add_argument("--out")
    args = parser.parse_args()
    sys.path.insert(0, args.python_dir)
    import numpy as np
    import formwork as fw

    mesh = fw.read_mesh(args.mesh)
    if args.scale != 1.0:
        mesh = fw.Mesh(np.asarray(mesh.vertices) * args.scale, np.asarray(mesh.faces))
    clamp = {"type": "clamp", "min": -5.0}
    if args.as_bound:
        clamp["as_bound"] = True
        if args.reach is not None:
            clamp["reach"] = args.reach
    doc = {"filters": [clamp], "solver": {}, "weights": {}}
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
    rings(mesh, before, after, areas)
    if args.out:
        fw.write_mesh(result, args.out)


def rings(mesh, before, after, areas):
    """Fillet measures by ring distance from the originally concave vertices (kappa2 < -5)."""
    import numpy as np
    faces = np.asarray(mesh.faces)
    n = len(before)
    neighbours = [set() for _ in range(n)]
    for a, b, c in faces:
        neighbours[a].update((b, c))
        neighbours[b].update((a, c))
        neighbours[c].update((a, b))
    ring = np.full(n, -1)
    frontier = list(np.nonzero(before < -5)[0])
    ring[frontier] = 0
    level = 0
    while frontier:
        level += 1
        nxt = []
        for v in frontier:
            for w in neighbours[v]:
                if ring[w] < 0:
                    ring[w] = level
                    nxt.append(w)
        frontier = nxt
    print("  ring: vertices; kappa2 in [-5.5, -1] before -> after; integrated kappa2 before -> after; "
          "max and rms of |kappa2 change|")
    for r in list(range(0, 8)) + [8]:
        sel = ring == r if r < 8 else ring >= 8
        if not sel.any():
            continue
        band_b = sel & (before >= -5.5) & (before <= -1)
        band_a = sel & (after >= -5.5) & (after <= -1)
        change = np.abs(after[sel] - before[sel])
        print(f"  {'>=8' if r == 8 else r:>3}: {int(sel.sum()):5d}; {int(band_b.sum()):4d} -> {int(band_a.sum()):4d}; "
              f"{float(areas[sel] @ before[sel]):8.4f} -> {float(areas[sel] @ after[sel]):8.4f}; "
              f"{change.max():7.3f}, rms {np.sqrt(np.mean(change ** 2)):.3f}")


if __name__ == "__main__":
    main()
