#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Bilateral (eq. 3.22) against isotropic smoothing of the curvatures on a noisy fandisk (thesis
Fig. 3.24): the same number of steps of each, the same spatial Gaussian; isotropic is the
bilateral filter with a curvature Gaussian so wide (sigma_curvature 1e9) that it weighs every
neighbour alike. Prints sigma (3.23) and what happens to the features of the clean model:

  position error   RMS distance of the vertices to the clean model's after moving the centroids
                   together, in mean edge lengths
  crease angle     mean |dihedral angle| over the clean model's crease edges (|angle| > 30
                   degrees there), in degrees: the sharpness kept across the features
  crease kappa     mean |kappa_d| over the crease vertices, kappa_d the principal curvature of
                   larger magnitude
  along variation  mean |kappa_d(a) - kappa_d(b)| over crease edges ab, divided by crease kappa:
                   how even the curvature is along the features, relative to their strength
  flat noise       RMS of kappa1 and kappa2 over the vertices whose clean curvatures are both
                   below 0.5 in magnitude (the planar and gently curved parts)

Usage: curvature_bilateral_compare.py PYTHON_DIR MESH OUT_DIR [--noise F] [--steps N]
       [--sigma-spatial S] [--sigma-curvature C] [--seed K] [--conformal W]
noise is the standard deviation of the displacement along the vertex normals, in mean edge
lengths. The noisy mesh and both results are written to OUT_DIR.
"""
import argparse
import json
import os
import sys


def edges_and_faces(faces):
    """Interior edges (a, b) with their two opposite vertices, from a triangle list."""
    table = {}
    for f in faces:
        for k in range(3):
            a, b, c = int(f[k]), int(f[(k + 1) % 3]), int(f[(k + 2) % 3])
            table.setdefault((min(a, b), max(a, b)), []).append(c)
    return [(a, b, o[0], o[1]) for (a, b), o in table.items() if len(o) == 2]


def dihedral(np, x, edges):
    """Unsigned angle between the normals of the two faces of each edge, in degrees."""
    e = np.array(edges)
    a, b, c, d = x[e[:, 0]], x[e[:, 1]], x[e[:, 2]], x[e[:, 3]]
    n1 = np.cross(b - a, c - a)
    n2 = np.cross(d - a, b - a)
    n1 /= np.linalg.norm(n1, axis=1, keepdims=True)
    n2 /= np.linalg.norm(n2, axis=1, keepdims=True)
    return np.degrees(np.arccos(np.clip((n1 * n2).sum(axis=1), -1, 1)))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("python_dir")
    parser.add_argument("mesh")
    parser.add_argument("out_dir")
    parser.add_argument("--noise", type=float, default=0.1)
    parser.add_argument("--steps", type=int, default=10)
    parser.add_argument("--sigma-spatial", type=float, default=1.0)
    parser.add_argument("--sigma-curvature", type=float, default=20.0)
    parser.add_argument("--seed", type=int, default=4)
    parser.add_argument("--conformal", type=float, default=None,
                        help="k_conf of both runs (default: the filters file default)")
    args = parser.parse_args()
    sys.path.insert(0, args.python_dir)
    import numpy as np
    import formwork as fw

    clean = fw.read_mesh(args.mesh)
    x0 = np.array(clean.vertices)
    faces = np.array(clean.faces)
    edge = float(np.mean(fw.edge_lengths(clean)))
    rng = np.random.default_rng(args.seed)
    normals = np.array(fw.vertex_normals(clean))
    noisy_x = x0 + normals * rng.normal(0.0, args.noise * edge, size=(len(x0), 1))
    noisy = fw.Mesh(noisy_x, faces)
    os.makedirs(args.out_dir, exist_ok=True)
    fw.write_mesh(noisy, os.path.join(args.out_dir, "noisy.off"), overwrite=True)

    interior = edges_and_faces(faces)
    creases = [e for e, angle in zip(interior, dihedral(np, x0, interior)) if angle > 30]
    k_clean = fw.curvature(clean)
    flat = (np.abs(k_clean["kappa1"]) < 0.5) & (np.abs(k_clean["kappa2"]) < 0.5)

    def measures(mesh):
        x = np.array(mesh.vertices)
        k = fw.curvature(mesh)
        k1, k2 = np.asarray(k["kappa1"]), np.asarray(k["kappa2"])
        dominant = np.where(np.abs(k1) >= np.abs(k2), k1, k2)
        crease_vertices = sorted({v for a, b, _, _ in creases for v in (a, b)})
        crease_kappa = np.mean(np.abs(dominant[crease_vertices]))
        along = np.mean([abs(dominant[a] - dominant[b]) for a, b, _, _ in creases]) / crease_kappa
        return {
            # Translation drift (the soft positions are weak) taken out: what remains is shape.
            "position_error": float(np.sqrt(np.mean(np.sum((x - x.mean(0) - x0 + x0.mean(0)) ** 2, axis=1))) / edge),
            "crease_angle": float(np.mean(dihedral(np, x, creases))),
            "crease_kappa": float(crease_kappa),
            "along_variation": float(along),
            "flat_noise": float(np.sqrt(np.mean(np.concatenate([k1[flat], k2[flat]]) ** 2))),
        }

    rows = {"clean": (measures(clean), None), "noisy": (measures(noisy), None)}
    cases = {"bilateral": args.sigma_curvature, "isotropic": 1e9}
    for name, sigma_curvature in cases.items():
        doc = {"filters": [{"type": "bilateral", "sigma_spatial": args.sigma_spatial,
                            "sigma_curvature": sigma_curvature, "steps": args.steps}]}
        if args.conformal is not None:
            doc["weights"] = {"conformal": args.conformal}
        result, report = fw.process_curvature(noisy, doc)
        fw.write_mesh(result, os.path.join(args.out_dir, name + ".off"), overwrite=True)
        with open(os.path.join(args.out_dir, name + ".report.json"), "w") as f:
            json.dump(report, f, indent=1)
        rows[name] = (measures(result), report)

    print(f"{os.path.basename(args.mesh)}: {len(x0)} vertices, {len(creases)} crease edges, "
          f"{int(flat.sum())} flat vertices; noise {args.noise} mean edge lengths along the normals "
          f"(seed {args.seed}); {args.steps} steps, sigma_spatial {args.sigma_spatial} one-ring radii, "
          f"bilateral sigma_curvature {args.sigma_curvature}")
    print(f"{'':10} {'sigma':>7} {'iter':>5} {'sec':>6} {'pos err':>8} {'crease deg':>10} "
          f"{'crease k':>9} {'along':>6} {'flat noise':>10}")
    for name, (m, report) in rows.items():
        s = f"{report['sigma']:7.3f} {report['iterations']:5d} {report['seconds']:6.1f}" if report else f"{'-':>7} {'-':>5} {'-':>6}"
        print(f"{name:10} {s} {m['position_error']:8.3f} {m['crease_angle']:10.2f} "
              f"{m['crease_kappa']:9.2f} {m['along_variation']:6.3f} {m['flat_noise']:10.3f}")


if __name__ == "__main__":
    main()
