# SPDX-License-Identifier: MIT
"""Bunny curvature clamp: limit the principal curvatures of the Stanford bunny and rebuild it.

Curvature-domain shape processing (thesis 3.6, the clamp filter of Fig. 3.23): the principal
curvatures kappa1 >= kappa2 of the input are estimated per vertex (Cohen-Steiner-Morvan tensor,
eq. 3.13), clamped to [--min, --max], and formwork.process_curvature reconstructs the surface
whose curvatures are closest to the clamped targets (principal-curvature energy 3.12 with a
dominant conformal energy and the re-initialization of 3.4). Sharp creases and tips, where
|kappa| is largest, are rounded off; the rest keeps its shape. Without --min/--max the bounds are
the --percentile-th percentiles of kappa2 (lower) and kappa1 (upper) of the input.

Input: --mesh (default: bunny00.off of the build's extracted libcgal-demo meshes).
Outputs in --out: bunny_clamped.off, report.json (the bounds; the largest and 99th-percentile
|kappa| before and after, measured on the result; the score sigma of eq. 3.23 and the
per-layer statistics of the engine's report) and, unless --no-render, kappa_before.png and
kappa_after.png (the principal curvature of larger magnitude, on one symmetric colour range).

Run:
    PYTHONPATH=build/python python3.11 resources/sessions/bunny_curvature_clamp.py --out out/bunny
    build/bin/formwork run resources/sessions/bunny_curvature_clamp.py --max 40 --out out/bunny40
(renders need a display: prefix xvfb-run -a -s '-screen 0 1280x800x24', or pass --no-render)
"""
import argparse
import sys
import time

import numpy as np

import formwork
import example_support as support

SCRIPT = "bunny_curvature_clamp"


def dominant_curvature(field):
    """Per vertex, the principal curvature of larger magnitude (signed)."""
    k1, k2 = field["kappa1"], field["kappa2"]
    return np.where(np.abs(k1) >= np.abs(k2), k1, k2)


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--mesh", default=str(support.default_mesh("bunny00.off")),
                        help="input mesh (the build's data/meshes/bunny00.off)")
    parser.add_argument("--out", default="out/bunny_curvature_clamp", help="output folder (out/bunny_curvature_clamp)")
    parser.add_argument("--min", type=float, default=None, help="lower bound of kappa (1/length; default: percentile)")
    parser.add_argument("--max", type=float, default=None, help="upper bound of kappa (1/length; default: percentile)")
    parser.add_argument("--percentile", type=float, default=95.0,
                        help="default bounds: this percentile of kappa1 and 100 minus it of kappa2 (95)")
    parser.add_argument("--max-iterations", type=int, default=20, help="solver steps per solve (20)")
    parser.add_argument("--reinitializations", type=int, default=1, help="re-initialization rounds, 3.4 (1)")
    support.add_render_argument(parser)
    args = parser.parse_args(argv)
    if not 50 < args.percentile < 100:
        parser.error(f"--percentile must be in (50, 100), got {args.percentile}")
    return args


def main(argv=None):
    args = parse_arguments(argv)
    out = support.Output(args.out, inputs=[args.mesh])
    start = time.monotonic()
    mesh = formwork.read_mesh(args.mesh)
    support.say(SCRIPT, f"read {args.mesh}: {mesh.num_vertices} vertices, {mesh.num_faces} triangles")
    before = formwork.curvature(mesh)
    low = args.min if args.min is not None else float(np.percentile(before["kappa2"], 100 - args.percentile))
    high = args.max if args.max is not None else float(np.percentile(before["kappa1"], args.percentile))
    if not low < high:
        raise RuntimeError(f"the clamp range [{low:g}, {high:g}] is empty")
    support.say(SCRIPT, f"kappa in [{before['kappa2'].min():.4g}, {before['kappa1'].max():.4g}], "
                        f"clamped to [{low:.4g}, {high:.4g}]")

    filters = {
        "description": f"principal curvatures clamped to [{low:g}, {high:g}]",
        "filters": [{"type": "clamp", "name": "clamp", "min": low, "max": high}],
        "solver": {"max_iterations": args.max_iterations, "reinitializations": args.reinitializations},
    }
    support.say(SCRIPT, "reconstructing (formwork.process_curvature)")
    result, solve = formwork.process_curvature(mesh, filters, support.solver_progress(SCRIPT))
    after = formwork.curvature(result)
    dominant_before, dominant_after = dominant_curvature(before), dominant_curvature(after)
    stats_before, stats_after = support.field_stats(dominant_before), support.field_stats(dominant_after)
    support.say(SCRIPT, f"max |kappa| {stats_before['max_abs']:.4g} -> {stats_after['max_abs']:.4g}, "
                        f"99th percentile {stats_before['p99_abs']:.4g} -> {stats_after['p99_abs']:.4g}; "
                        f"sigma {solve['sigma']:.4g}, {solve['iterations']} iterations")
    out.write_mesh("bunny_clamped.off", result, key="mesh")

    renders = {}
    if not args.no_render:
        limit = float(max(abs(low), abs(high)) * 1.5)
        support.render(out, "kappa_before.png", mesh, dominant_before, title="kappa (input)", range=limit)
        support.render(out, "kappa_after.png", result, dominant_after, title="kappa (clamped)", range=limit)
        renders = {"before": out.written["kappa_before.png"], "after": out.written["kappa_after.png"]}

    # Outside the bounds: the share of the surface whose dominant curvature the clamp targeted.
    outside_before = float(np.mean((dominant_before < low) | (dominant_before > high)))
    outside_after = float(np.mean((dominant_after < low) | (dominant_after > high)))
    report = {
        "script": SCRIPT,
        "thesis": "3.6 (curvature-domain processing, clamp filter of Fig. 3.23)",
        "arguments": vars(args),
        "input": {"path": args.mesh, "vertices": mesh.num_vertices, "faces": mesh.num_faces},
        "clamp": {"min": low, "max": high},
        "filters": filters,
        "kappa_before": stats_before,
        "kappa_after": stats_after,
        "outside_bounds_fraction": {"before": outside_before, "after": outside_after},
        "processing": solve,
        "renders": renders,
        "seconds": time.monotonic() - start,
    }
    report["summary"] = {"max_abs_kappa_before": stats_before["max_abs"], "max_abs_kappa_after": stats_after["max_abs"],
                         "p99_abs_kappa_before": stats_before["p99_abs"], "p99_abs_kappa_after": stats_after["p99_abs"],
                         "sigma": solve["sigma"], "iterations": solve["iterations"]}
    report["outputs"] = dict(out.written, report=str(out.folder / "report.json"))
    out.write_json("report.json", report)
    support.say(SCRIPT, f"wrote {', '.join(sorted(out.written.values()))}")
    return 0


if __name__ == "__main__":
    support.run_main(SCRIPT, lambda: main(sys.argv[1:]))
