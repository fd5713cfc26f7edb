# SPDX-License-Identifier: MIT
"""The peer of the handle-drag benchmark: libigl's ARAP (PyPI `libigl`), precomputation plus 10
iterations, with the vertex sets written by handle_drag_setup.py. Prints the seconds of each
phase and the mean handle displacement reached (the handle is a hard constraint in both).

usage: python3 peer_igl_arap.py MESH.off PREFIX   (run in a venv with libigl installed)"""
import sys
import time

import igl
import numpy as np


def main():
    mesh, prefix = sys.argv[1], sys.argv[2]
    sets = np.load(prefix + ".npz")
    v, f = igl.read_triangle_mesh(mesh)
    fixed, handle, shift = sets["fixed"], sets["handle"], sets["shift"]
    b = np.concatenate([fixed, handle])
    bc = v[b].copy()
    bc[len(fixed):] += shift
    start = time.perf_counter()
    arap = igl.ARAPData()
    arap.max_iter = 10
    igl.arap_precomputation(v, f.astype(np.int64), 3, b.astype(np.int32), arap)
    precompute = time.perf_counter() - start
    start = time.perf_counter()
    result = igl.arap_solve(bc, arap, v.copy())
    solve = time.perf_counter() - start
    displacement = np.linalg.norm(result[handle] - v[handle], axis=1).mean()
    free = np.setdiff1d(np.arange(len(v)), b)
    print(f"libigl ARAP: precompute {precompute:.3f} s, 10 iterations {solve:.3f} s, "
          f"total {precompute + solve:.3f} s; handle displacement {displacement:.4f}; "
          f"finite {np.isfinite(result).all()}; mean free-vertex motion "
          f"{np.linalg.norm(result[free] - v[free], axis=1).mean():.4f}")


if __name__ == "__main__":
    main()
