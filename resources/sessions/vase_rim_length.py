# SPDX-License-Identifier: MIT
"""Vase rim length: widen (or narrow) the rim of a vase by prescribing its length.

A vase is generated as a surface of revolution (formwork.surface_of_revolution; no vase ships
in any package, and the generated one has a known profile): a bulb, a neck and a flared lip,
open at the top and at the bottom. The rim (the top boundary loop) gets a length constraint of
--factor times its length (thesis 3.3, the length constraint 3.16, as in the sphere example of
Fig. 3.3), the bottom loop is held fixed, and formwork.deform finds the shape that meets the
rim length while preserving angles (conformal energy) and, weakly, areas elsewhere.

Outputs in --out: vase.off (the generated input), vase_rim.off (the result), report.json (the
rim's target, initial and achieved lengths and the relative error, measured on the result
mesh, plus the solver report) and, unless --no-render, vase_rim.png (the result coloured by
how far each vertex moved).

Run:
    PYTHONPATH=build/python python3.11 resources/sessions/vase_rim_length.py --out out/vase
    build/bin/formwork run resources/sessions/vase_rim_length.py --factor 0.7 --out out/vase_narrow
(renders need a display: prefix xvfb-run -a -s '-screen 0 1280x800x24', or pass --no-render)
"""
import argparse
import math
import sys
import time

import numpy as np

import formwork
import example_support as support

SCRIPT = "vase_rim_length"


def vase_radius(z, height):
    """The profile r(z) for z in [0, height]: a bulb at a third of the height, a neck, and a
    lip flaring out at the top; always positive."""
    t = z / height
    return height * (0.30 + 0.15 * math.sin(1.5 * math.pi * t) + 0.10 * t ** 4)


def loop_length(vertices, loop):
    points = vertices[np.asarray(loop)]
    return float(np.linalg.norm(points - np.roll(points, -1, axis=0), axis=1).sum())


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--out", default="out/vase_rim_length", help="output folder (out/vase_rim_length)")
    parser.add_argument("--factor", type=float, default=1.3,
                        help="rim length as a multiple of the generated rim's (1.3; 0.7 narrows it)")
    parser.add_argument("--height", type=float, default=1.0, help="vase height (1.0)")
    parser.add_argument("--rings", type=int, default=24, help="bands along the height (24)")
    parser.add_argument("--segments", type=int, default=48, help="vertices around (48)")
    parser.add_argument("--conformal", type=float, default=1.0, help="weight of angle preservation (1)")
    parser.add_argument("--areal", type=float, default=1e-3, help="weight of area preservation (1e-3)")
    parser.add_argument("--max-iterations", type=int, default=50, help="solver steps (50)")
    support.add_render_argument(parser)
    args = parser.parse_args(argv)
    if not args.factor > 0:
        parser.error(f"--factor must be > 0, got {args.factor}")
    if args.rings < 2 or args.segments < 3:
        parser.error("--rings must be >= 2 and --segments >= 3")
    return args


def main(argv=None):
    args = parse_arguments(argv)
    out = support.Output(args.out)
    start = time.monotonic()

    vase = formwork.surface_of_revolution(lambda z: vase_radius(z, args.height), 0.0, args.height,
                                          rings=args.rings, segments=args.segments)
    vertices = vase.vertices
    loops = sorted(formwork.boundary_loops(vase), key=lambda loop: vertices[np.asarray(loop), 2].mean())
    if len(loops) != 2:
        raise RuntimeError(f"expected the vase to have 2 boundary loops, found {len(loops)}")
    bottom, rim = [list(map(int, loop)) for loop in loops]
    initial = loop_length(vertices, rim)
    target = args.factor * initial
    support.say(SCRIPT, f"vase of {vase.num_vertices} vertices, {vase.num_faces} triangles; "
                        f"rim length {initial:.4f}, target {target:.4f} (x{args.factor:g})")
    out.write_mesh("vase.off", vase, key="input_mesh")

    setup = {
        "description": f"vase rim length x{args.factor:g}, bottom loop fixed",
        "weights": {"conformal": args.conformal, "areal": args.areal, "position": 0.0},
        "fixed": [bottom],
        "constraints": [{"type": "length", "name": "rim", "factor": args.factor,
                         "path": {"vertices": rim, "closed": True}}],
        "solver": {"minimizer": "gauss_newton", "max_iterations": args.max_iterations},
    }
    support.say(SCRIPT, "solving (formwork.deform)")
    deformed, solve = formwork.deform(vase, setup, support.solver_progress(SCRIPT))
    achieved = loop_length(deformed.vertices, rim)
    error = abs(achieved - target) / target
    moved = np.linalg.norm(deformed.vertices - vertices, axis=1)
    bottom_moved = float(moved[bottom].max())
    support.say(SCRIPT, f"rim length {achieved:.4f} (target {target:.4f}, relative error {100 * error:.3f}%), "
                        f"{solve['iterations']} iterations, {solve['termination']}")
    out.write_mesh("vase_rim.off", deformed, key="mesh")

    renders = {}
    if not args.no_render:
        support.render(out, "vase_rim.png", deformed, moved, title="displacement", colormap="sequential")
        renders["displacement"] = out.written["vase_rim.png"]

    report = {
        "script": SCRIPT,
        "thesis": "3.3 (length constraint 3.16, Fig. 3.3)",
        "arguments": vars(args),
        "vase": {"height": args.height, "vertices": vase.num_vertices, "faces": vase.num_faces,
                 "rim_vertices": len(rim), "bottom_vertices": len(bottom)},
        "rim": {"factor": args.factor, "initial_length": initial, "target_length": target,
                "achieved_length": achieved, "relative_error": error},
        "bottom_max_displacement": bottom_moved,
        "max_displacement": float(moved.max()),
        "solve": solve,
        "renders": renders,
        "seconds": time.monotonic() - start,
    }
    report["summary"] = {"rim_target": target, "rim_achieved": achieved,
                         "rim_error_pct": 100 * error, "iterations": solve["iterations"]}
    report["outputs"] = dict(out.written, report=str(out.folder / "report.json"))
    out.write_json("report.json", report)
    support.say(SCRIPT, f"wrote {', '.join(sorted(out.written.values()))}")
    return 0


if __name__ == "__main__":
    support.run_main(SCRIPT, lambda: main(sys.argv[1:]))
