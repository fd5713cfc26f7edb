# SPDX-License-Identifier: MIT
"""Fandisk bend: double the normal curvature along a plane section of the fandisk.

Thesis Fig. 3.13 (section 3.3, the normal-curvature constraint 3.17/3.18): the section of the
fandisk with the plane z = --section-z is the constrained curve; the surface's normal curvature
along it is prescribed as --factor times the undeformed one, the metric (conformal and areal
energies) and, weakly, the principal curvatures are preserved elsewhere, and the vertices below
z = --fix-below are held in place. This is the script version of
`formwork deform fandisk.off --constraints resources/constraints/fandisk_bend.json`; edit the
setup dict in main() to try other curves, factors or weights.

Input: --mesh (default: fandisk.off of the build's extracted libcgal-demo meshes).
Outputs in --out: fandisk_bend.off (the result), fandisk_bend.session.json (the session: mesh,
setup and result, which formwork-gui opens and formwork.Session.load reads), report.json (per constraint the target,
initial and achieved normal curvature and the relative error; the solver report; the largest
displacement) and, unless --no-render, fandisk_before.png / fandisk_bend.png (the mean
curvature of the input and the result, on one colour range).

Run:
    PYTHONPATH=build/python python3.11 resources/sessions/fandisk_bend.py --out out/fandisk
    build/bin/formwork run resources/sessions/fandisk_bend.py --factor 3 --out out/fandisk3
(renders need a display: prefix xvfb-run -a -s '-screen 0 1280x800x24', or pass --no-render)
"""
import argparse
import sys
import time

import numpy as np

import formwork
import example_support as support

SCRIPT = "fandisk_bend"


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--mesh", default=str(support.default_mesh("fandisk.off")),
                        help="input mesh (the build's data/meshes/fandisk.off)")
    parser.add_argument("--out", default="out/fandisk_bend", help="output folder (out/fandisk_bend)")
    parser.add_argument("--factor", type=float, default=2.0,
                        help="normal curvature along the section as a multiple of the input's (2)")
    parser.add_argument("--section-z", type=float, default=0.1, help="the section plane z = Z (0.1)")
    parser.add_argument("--fix-below", type=float, default=-0.4,
                        help="vertices with z below this stay fixed (-0.4)")
    parser.add_argument("--weight", type=float, default=10.0, help="weight of the constraint (10)")
    parser.add_argument("--max-iterations", type=int, default=30, help="solver steps (30)")
    support.add_render_argument(parser)
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_arguments(argv)
    out = support.Output(args.out, inputs=[args.mesh])
    start = time.monotonic()
    mesh = formwork.read_mesh(args.mesh)
    support.say(SCRIPT, f"read {args.mesh}: {mesh.num_vertices} vertices, {mesh.num_faces} triangles")

    # The same document as resources/constraints/fandisk_bend.json (docs/constraints.md).
    setup = {
        "description": f"normal curvature along z = {args.section_z:g} x{args.factor:g}",
        "weights": {"conformal": 1.0, "areal": 1.0, "curvature": 1e-3, "position": 0.0},
        "fixed": [{"below_plane": {"point": [0, 0, args.fix_below], "normal": [0, 0, 1]}}],
        "constraints": [{"type": "normal_curvature", "name": "section", "factor": args.factor,
                         "weight": args.weight,
                         "path": {"plane": {"point": [0.0, 0.0, args.section_z], "normal": [0, 0, 1]}}}],
        "solver": {"minimizer": "gauss_newton", "max_iterations": args.max_iterations},
    }
    # A session holds the mesh, the setup and the result, and is saved beside the outputs:
    # `formwork-gui OUT/fandisk_bend.session.json` shows the bent fandisk, and
    # formwork.Session.load(...).solve() repeats this solve exactly (docs/sessions.md).
    session = formwork.Session(args.mesh)
    session.setup = setup
    support.say(SCRIPT, "solving (formwork.Session.solve: formwork.deform on the session's mesh and setup)")
    solve = session.solve(progress=support.solver_progress(SCRIPT))
    deformed = session.result_mesh()
    section = solve["constraints"][0]
    moved = np.linalg.norm(deformed.vertices - mesh.vertices, axis=1)
    support.say(SCRIPT, f"normal curvature along the section: initial {section['initial']:.4g}, "
                        f"target {section['target']:.4g}, achieved {section['achieved']:.4g} "
                        f"(relative error {100 * section['relative_error']:.2f}%); "
                        f"{solve['iterations']} iterations, {solve['termination']}")
    out.write_mesh("fandisk_bend.off", deformed, key="mesh")
    session.save(out.path("fandisk_bend.session.json", key="session"))

    renders = {}
    if not args.no_render:
        before = formwork.curvature(mesh)["mean"]
        after = formwork.curvature(deformed)["mean"]
        # One symmetric range for both, so the colours compare.
        limit = float(np.percentile(np.abs(np.concatenate([before, after])), 98))
        support.render(out, "fandisk_before.png", mesh, before, title="mean curvature (input)", range=limit)
        support.render(out, "fandisk_bend.png", deformed, after, title="mean curvature (bent)", range=limit)
        renders = {"before": out.written["fandisk_before.png"], "after": out.written["fandisk_bend.png"]}

    report = {
        "script": SCRIPT,
        "thesis": "Fig. 3.13 (3.3, normal-curvature constraint 3.17, 3.18)",
        "arguments": vars(args),
        "input": {"path": args.mesh, "vertices": mesh.num_vertices, "faces": mesh.num_faces},
        "setup": setup,
        "section": section,
        "max_displacement": float(moved.max()),
        "moved_vertices": int((moved > 1e-9).sum()),
        "solve": solve,
        "renders": renders,
        "seconds": time.monotonic() - start,
    }
    report["summary"] = {"kn_initial": section["initial"], "kn_target": section["target"],
                         "kn_achieved": section["achieved"],
                         "kn_error_pct": 100 * section["relative_error"], "iterations": solve["iterations"]}
    report["outputs"] = dict(out.written, report=str(out.folder / "report.json"))
    out.write_json("report.json", report)
    support.say(SCRIPT, f"wrote {', '.join(sorted(out.written.values()))}")
    return 0


if __name__ == "__main__":
    support.run_main(SCRIPT, lambda: main(sys.argv[1:]))
