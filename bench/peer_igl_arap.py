# SPDX-License-Identifier: MIT
"""The peer of the handle-drag benchmark: libigl's ARAP (PyPI `libigl`), precomputation plus 10
iterations, with the vertex sets written by handle_drag_setup.py. Prints the seconds of each
phase and the mean handle displacement reached (the handle is a hard constraint in both).
With OUT.off it also writes the result (the input's vertex order and faces), which
bench/deformation_energy_at scores with formwork's energy, so the two can be compared at equal
quality; ITERATIONS (default 10) changes ARAP's iteration count.

usage: python3 peer_igl_arap.py MESH.off PREFIX [OUT.off [ITERATIONS]]
  (run in a venv with libigl installed)"""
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
    iterations = int(sys.argv[4]) if len(sys.argv) > 4 else 10
    arap.max_iter = iterations
    igl.arap_precomputation(v, f.astype(np.int64), 3, b.astype(np.int32), arap)
    precompute = time.perf_counter() - start
    start = time.perf_counter()
    result = igl.arap_solve(bc, arap, v.copy())
    solve = time.perf_counter() - start
    displacement = np.linalg.norm(result[handle] - v[handle], axis=1).mean()
    free = np.setdiff1d(np.arange(len(v)), b)
    print(f"libigl ARAP: precompute {precompute:.3f} s, {iterations} iterations {solve:.3f} s, "
          f"total {precompute + solve:.3f} s; handle displacement {displacement:.4f}; "
          f"finite {np.isfinite(result).all()}; mean free-vertex motion "
          f"{np.linalg.norm(result[free] - v[free], axis=1).mean():.4f}")
    if len(sys.argv) > 3:
        write_off(sys.argv[3], result, f)


def write_off(path, vertices, faces):
    """OFF with full double precision: the energy near the minimum needs every digit."""
    with open(path, "w") as out:
        out.write(f"OFF\n{len(vertices)} {len(faces)} 0\n")
        out.writelines(f"{x!r} {y!r} {z!r}\n" for x, y, z in vertices.tolist())
        out.writelines(f"3 {a} {b} {c}\n" for a, b, c in faces.tolist())


if __name__ == "__main__":
    main()
