# SPDX-License-Identifier: MIT
"""Writes the constraints file of the handle-drag benchmark for a mesh: the lowest 10% of the
vertices by z are fixed, the highest 5% move +x by 15% of the bounding-box diagonal, with
isometric weights (k_conf = k_areal = 1). The same vertex sets are written to a .npz file so
the peer (libigl's ARAP) drags exactly the same handle.

usage: python3 handle_drag_setup.py MESH.off OUT_PREFIX [minimizer]"""
import json
import sys

import numpy as np


def read_off_vertices(path):
    with open(path) as stream:
        tokens = [line.split("#")[0].split() for line in stream]
    tokens = [t for t in tokens if t]
    header = tokens[0]
    counts = header[1:] if len(header) > 1 else tokens[1]
    first = 1 if len(header) > 1 else 2
    vertex_count = int(counts[0])
    return np.array([[float(x) for x in t[:3]] for t in tokens[first:first + vertex_count]])


def main():
    mesh, prefix = sys.argv[1], sys.argv[2]
    minimizer = sys.argv[3] if len(sys.argv) > 3 else "gauss_newton"
    vertices = read_off_vertices(mesh)
    order = np.argsort(vertices[:, 2], kind="stable")
    count = len(vertices)
    fixed = np.sort(order[: count // 10])
    handle = np.sort(order[count - count // 20:])
    diagonal = np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0))
    shift = [0.15 * diagonal, 0.0, 0.0]
    setup = {
        "description": f"handle drag of {mesh}: lowest 10% fixed, highest 5% moved +x by 15% of the diagonal",
        "weights": {"conformal": 1.0, "areal": 1.0, "curvature": 0.0, "position": 0.0},
        "fixed": [fixed.tolist()],
        "constraints": [{"type": "position", "name": "handle", "vertices": handle.tolist(), "translate": shift}],
        "solver": {"minimizer": minimizer, "max_iterations": 30, "function_tolerance": 1e-6},
    }
    with open(prefix + ".json", "w") as stream:
        json.dump(setup, stream)
    np.savez(prefix + ".npz", fixed=fixed, handle=handle, shift=np.array(shift))
    print(f"{count} vertices, {len(fixed)} fixed, {len(handle)} in the handle, shift {shift[0]:.4f}")


if __name__ == "__main__":
    main()
