# SPDX-License-Identifier: MIT
"""Photo straightening: undo a fisheye lens by making the images of straight lines straight.

Image deformation (thesis 3.5, Fig. 3.14): the photo is triangulated with every constrained
curve as a chain of mesh edges, the mesh is deformed in the plane by the conformal and areal
energies with a zero-path-curvature ("straight") constraint on each curve, and the photo is
rendered onto the deformed mesh (formwork.deform_image).

By default the case is built by scripts/make_fisheye_case.py (imported, not copied): opencv-doc's
building.jpg, upscaled to 1000 pixels wide, resampled through a known equidistant fisheye lens
(formwork.lens), with 10 + 10 curves that are the fisheye images of straight lines of the
photo. Give --photo and --constraints to straighten your own photo instead (constraints file:
docs/image_deformation.md).

Outputs in --out: case/fisheye.png and case/fisheye.json (the generated input, unless --photo),
corrected.png (the straightened photo), deformed.obj (the deformed triangulation) and
report.json: per curve the RMS and largest deviation in pixels from its best-fitting straight
line, in the input and in the result (measured here on the curve's mesh vertices, and the
engine's own figures), and the solver report.

Run:
    PYTHONPATH=build/python python3.11 resources/sessions/photo_straighten.py --out out/photo
    build/bin/formwork run resources/sessions/photo_straighten.py --max-edge-px 40 --out out/photo_coarse
"""
import argparse
import json
import sys
import time

import numpy as np

import formwork
import example_support as support

SCRIPT = "photo_straighten"


def line_deviation(points):
    """RMS and largest distance (pixels) of 2D points from their best-fitting straight line
    (total least squares)."""
    points = np.asarray(points, dtype=float)
    centred = points - points.mean(axis=0)
    normal = np.linalg.svd(centred, full_matrices=False)[2][-1]
    distance = np.abs(centred @ normal)
    return float(np.sqrt(np.mean(distance ** 2))), float(distance.max())


def nearest_vertices(vertices, points):
    """Index of the nearest of `vertices` (N, 2) for each of `points` (M, 2), with the distance."""
    index = np.empty(len(points), dtype=np.int64)
    distance = np.empty(len(points))
    for start in range(0, len(points), 64):
        chunk = points[start:start + 64]
        d2 = ((chunk[:, None, :] - vertices[None, :, :]) ** 2).sum(axis=2)
        index[start:start + 64] = d2.argmin(axis=1)
        distance[start:start + 64] = np.sqrt(d2.min(axis=1))
    return index, distance


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--out", default="out/photo_straighten", help="output folder (out/photo_straighten)")
    parser.add_argument("--photo", help="your own photo (PNG/JPEG); default: the generated fisheye case")
    parser.add_argument("--constraints", help="its constraints file (JSON, pixel coordinates); with --photo")
    parser.add_argument("--max-edge-px", type=float, default=20.0,
                        help="triangulation edge length far from the curves, generated case (20)")
    parser.add_argument("--max-iterations", type=int, default=None, help="solver steps (the engine's default)")
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_arguments(argv)
    if bool(args.photo) != bool(args.constraints):
        raise RuntimeError("--photo and --constraints go together")
    out = support.Output(args.out, inputs=[args.photo, args.constraints])
    start = time.monotonic()
    case_info = None
    if args.photo:
        photo_path, constraints_path = args.photo, args.constraints
    else:
        maker = support.load_script("make_fisheye_case")
        support.say(SCRIPT, "building the fisheye case (scripts/make_fisheye_case.py)")
        case = maker.write_case(out.folder / "case", args.max_edge_px)
        photo_path, constraints_path = case["photo"], case["constraints"]
        lens = case["lens"]
        case_info = {key: case[key] for key in ("source", "width", "height", "curves", "max_edge_px")}
        case_info["lens"] = {"model": "equidistant", "f_pinhole_px": lens.f_pinhole, "f_fisheye_px": lens.f_fisheye}
        out.written.update(input_photo=photo_path, input_constraints=constraints_path)
    out.add_input(photo_path)
    out.add_input(constraints_path)

    with open(constraints_path) as f:
        constraints = json.load(f)
    if args.max_iterations is not None:
        constraints.setdefault("solver", {})["max_iterations"] = args.max_iterations
    photo = formwork.read_image(photo_path)
    support.say(SCRIPT, f"photo {photo_path}: {photo.shape[1]}x{photo.shape[0]}, "
                        f"{len(constraints['constraints'])} constraints; solving (formwork.deform_image)")
    result = formwork.deform_image(photo, constraints, support.solver_progress(SCRIPT))
    formwork.write_image(str(out.path("corrected.png", "corrected")), result.image)
    formwork.write_mesh(result.deformed_mesh, str(out.path("deformed.obj", "deformed_mesh")), overwrite=True)

    # Straightness of every straight curve before and after, on the curve's own mesh vertices.
    rest = result.rest_mesh.vertices[:, :2]
    deformed = result.deformed_mesh.vertices[:, :2]
    lines = []
    for number, (constraint, engine) in enumerate(zip(constraints["constraints"], result.report["constraints"])):
        if constraint["type"] != "straight":
            continue
        polyline = np.asarray(constraint["polyline"], dtype=float)
        index, snap = nearest_vertices(rest, polyline)
        rms_in, max_in = line_deviation(polyline)
        rms_out, max_out = line_deviation(deformed[index])
        lines.append({"constraint": number, "points": len(polyline), "snap_px": float(snap.max()),
                      "input_rms_px": rms_in, "input_max_px": max_in,
                      "result_rms_px": rms_out, "result_max_px": max_out,
                      "engine_initial_rms_px": engine.get("initial_rms_deviation_px"),
                      "engine_rms_px": engine.get("rms_deviation_px"),
                      "engine_max_px": engine.get("max_deviation_px")})
    if not lines:
        raise RuntimeError(f"{constraints_path} has no straight constraints to measure")
    input_rms = float(np.sqrt(np.mean([line["input_rms_px"] ** 2 for line in lines])))
    result_rms = float(np.sqrt(np.mean([line["result_rms_px"] ** 2 for line in lines])))
    input_max = max(line["input_max_px"] for line in lines)
    result_max = max(line["result_max_px"] for line in lines)
    support.say(SCRIPT, f"{len(lines)} lines: deviation from straight RMS {input_rms:.3f} -> {result_rms:.3f} px, "
                        f"largest {input_max:.3f} -> {result_max:.3f} px")

    solve = {key: value for key, value in result.report.items() if key != "iterations_report"}
    report = {
        "script": SCRIPT,
        "thesis": "3.5, Fig. 3.14 (straight lines by zero path curvature)",
        "arguments": vars(args),
        "case": case_info,
        "input": {"photo": photo_path, "constraints": constraints_path,
                  "width": int(photo.shape[1]), "height": int(photo.shape[0])},
        "mesh": {"vertices": result.rest_mesh.num_vertices, "faces": result.rest_mesh.num_faces},
        "straightness": {"lines": len(lines), "input_rms_px": input_rms, "result_rms_px": result_rms,
                         "input_max_px": input_max, "result_max_px": result_max},
        "lines": lines,
        "solve": solve,
        "seconds": time.monotonic() - start,
    }
    report["summary"] = {"lines": len(lines), "input_rms_px": input_rms, "result_rms_px": result_rms,
                         "result_max_px": result_max, "iterations": solve.get("iterations")}
    report["outputs"] = dict(out.written, report=str(out.folder / "report.json"))
    out.write_json("report.json", report)
    support.say(SCRIPT, f"wrote {', '.join(sorted(set(out.written.values())))}")
    return 0


if __name__ == "__main__":
    support.run_main(SCRIPT, lambda: main(sys.argv[1:]))
