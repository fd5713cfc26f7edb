#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Where a bunny edit (enhance by default) misses its targets, and how its first solve went.

bunny00 stands on y = -0.493; the vertices below y = -0.47 are fixed, as in the tests and the
benchmark. Prints sigma (3.23), the remaining error sum_i A_vi |kappa-hat_i - kappa'_i|^2 split
by zone and divided by the whole initial error (so the zones add up to 1 - sigma): the fixed
vertices, the first and the second and third rings around them, the tenth of the free vertices
with the largest edit, the rest, and bins of the turning angle per vertex (larger |kappa| times
its mean edge length). Vertices whose curvature cannot change (fixed with a fixed one-ring) keep
their original curvatures as targets, as ProcessCurvature does. With --iterations, the first
solve's iteration log (cost, max |J^T f|, step size).

Usage: curvature_bunny_zones.py PYTHON_DIR MESH [--filter JSON] [--solver JSON] [--weights JSON]
       [--iterations]
MESH: bunny00.off, or a decimated copy (the ctest's decimation: OpenMesh's quadric decimater).
"""
import argparse
import json
import sys


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("python_dir")
    parser.add_argument("mesh")
    parser.add_argument("--filter", default='{"type": "enhance"}')
    parser.add_argument("--solver", default="{}")
    parser.add_argument("--weights", default="{}")
    parser.add_argument("--iterations", action="store_true")
    args = parser.parse_args()
    sys.path.insert(0, args.python_dir)
    import numpy as np
    import formwork as fw

    mesh = fw.read_mesh(args.mesh)
    x, faces = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    doc = {"fixed": [{"below_plane": {"point": [0, -0.47, 0], "normal": [0, 1, 0]}}],
           "filters": [json.loads(args.filter)], "solver": json.loads(args.solver),
           "weights": json.loads(args.weights)}
    areas = np.asarray(fw.barycentric_vertex_areas(mesh))
    original = fw.curvature(mesh)
    k1, k2 = np.asarray(original["kappa1"]), np.asarray(original["kappa2"])
    target = fw.curvature_targets(mesh, doc)[0]
    fixed = x[:, 1] < -0.47
    frozen = fixed.copy()
    for f in faces:
        if not fixed[f].all():
            frozen[f] = False
    t1 = np.where(frozen, k1, target["kappa1"])
    t2 = np.where(frozen, k2, target["kappa2"])
    log = []
    result, report = fw.process_curvature(mesh, doc, lambda r: log.append(r) or True)
    achieved = fw.curvature(result)
    a1, a2 = np.asarray(achieved["kappa1"]), np.asarray(achieved["kappa2"])
    remaining = areas * ((t1 - a1) ** 2 + (t2 - a2) ** 2)
    initial = areas * ((t1 - k1) ** 2 + (t2 - k2) ** 2)
    total = initial.sum()
    print(f"{args.mesh}: {len(x)} vertices, {int(fixed.sum())} fixed ({int(frozen.sum())} frozen); sigma "
          f"{report['sigma']:.4f} (recomputed {1 - remaining.sum() / total:.4f}), {report['iterations']} "
          f"iterations, {report['solves']} solves ({report['kept_solves']} kept), termination {report['termination']}")
    ring = np.where(fixed, 0, 99)
    neighbours = [[] for _ in range(len(x))]
    for f in faces:
        for i in range(3):
            neighbours[f[i]].append(f[(i + 1) % 3])
            neighbours[f[(i + 1) % 3]].append(f[i])
    frontier = list(np.where(fixed)[0])
    for r in range(1, 4):
        next_frontier = []
        for v in frontier:
            for u in neighbours[v]:
                if ring[u] == 99:
                    ring[u] = r
                    next_frontier.append(u)
        frontier = next_frontier
    edit = np.hypot(t1 - k1, t2 - k2)
    large = (ring > 3) & (edit >= np.quantile(edit[~fixed], 0.9))
    zones = {"fixed": fixed, "ring 1 around the base": ring == 1, "rings 2 and 3": (ring == 2) | (ring == 3),
             "largest tenth of the edits": large, "rest": (ring > 3) & ~large}
    for name, m in zones.items():
        print(f"  {name:28} {int(m.sum()):6} vertices: {remaining[m].sum() / total:.3f} of 1 - sigma "
              f"{remaining.sum() / total:.3f} (initial share {initial[m].sum() / total:.3f})")
    edge_sum, edge_count = np.zeros(len(x)), np.zeros(len(x))
    for f in faces:
        for i in range(3):
            a, b = f[i], f[(i + 1) % 3]
            length = np.linalg.norm(x[a] - x[b])
            edge_sum[[a, b]] += length
            edge_count[[a, b]] += 1
    turning = np.maximum(np.abs(k1), np.abs(k2)) * edge_sum / np.maximum(edge_count, 1)
    for low, high in ((0, 0.1), (0.1, 0.3), (0.3, 0.6), (0.6, np.inf)):
        m = (ring > 0) & (turning >= low) & (turning < high)
        if initial[m].sum() > 0:
            print(f"  turning angle in [{low}, {high}) rad: {int(m.sum())} free vertices, zone sigma "
                  f"{1 - remaining[m].sum() / initial[m].sum():.3f}, {remaining[m].sum() / total:.3f} of 1 - sigma")
    asked = np.stack([t1 - k1, t2 - k2], 1)
    done = np.stack([a1 - k1, a2 - k2], 1)
    print(f"  realized share of the edit (area-weighted projection): "
          f"{(areas[:, None] * done * asked).sum() / (areas[:, None] * asked * asked).sum():.3f}")
    if args.iterations:
        for r in log:
            print(f"    iteration {r['iteration']}: cost {r['cost']:.6f}, max |J^T f| {r['max_gradient']:.1f}, "
                  f"step {r['step_size']:.3g}")


if __name__ == "__main__":
    main()
