# SPDX-License-Identifier: MIT
"""Batch over a folder: curvature statistics and one edit for every mesh, a report per file.

The overnight-run pattern: every file of --folder matching --pattern (a glob, repeatable) is
read, its principal curvatures are estimated (thesis eq. 3.13) and summarised, one edit is
applied and the result's curvatures summarised again:
  smooth  curvature-domain smoothing (thesis 3.6, the cross-scale filter of Fig. 3.21): the
          curvatures at --smooth-radius one-ring radii become the targets and the surface is
          reconstructed (formwork.process_curvature);
  area    the total surface area scaled by --area-factor with angles preserved (an area
          constraint on every face, formwork.deform, thesis 3.3);
  none    statistics only.
A file that cannot be read or processed (bad syntax, defects, a solver failure) is reported as
failed and the loop goes on; files with more than --max-vertices vertices are skipped. The exit
code is 1 if any file failed, else 0.

Input: --folder (default: the build's data/meshes, the libcgal-demo meshes).
Outputs in --out: one <name>.json report and one <name>.<edit>.off mesh per file, and
summary.json (every file with its status, error, sizes and key numbers) plus summary.md (the
same as a table). Inputs are never written to.

Run:
    PYTHONPATH=build/python python3.11 resources/sessions/batch_folder.py --out out/batch
    build/bin/formwork run resources/sessions/batch_folder.py --folder my_scans --pattern '*.ply' --edit area
"""
import argparse
import pathlib
import sys
import time
import traceback

import numpy as np

import formwork
import example_support as support

SCRIPT = "batch_folder"
EDITS = ("smooth", "area", "none")


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--folder", default=str(support.mesh_dir()),
                        help="folder of meshes (the build's data/meshes)")
    parser.add_argument("--pattern", action="append",
                        help="glob of file names in the folder, repeatable (*.off; also *.obj, *.ply, *.stl)")
    parser.add_argument("--out", default="out/batch_folder", help="output folder (out/batch_folder)")
    parser.add_argument("--edit", default="smooth", choices=EDITS, help="the edit per mesh (smooth)")
    parser.add_argument("--smooth-radius", type=float, default=3.0,
                        help="smooth: the scale of the target curvatures, in one-ring radii (3)")
    parser.add_argument("--area-factor", type=float, default=1.2, help="area: factor of the total area (1.2)")
    parser.add_argument("--max-vertices", type=int, default=3000,
                        help="skip larger meshes (3000; 0: no limit)")
    parser.add_argument("--max-iterations", type=int, default=10, help="solver steps per mesh (10)")
    args = parser.parse_args(argv)
    args.pattern = args.pattern or ["*.off"]
    return args


def curvature_summary(mesh):
    field = formwork.curvature(mesh)
    return {name: support.field_stats(field[name]) for name in ("kappa1", "kappa2", "mean", "gaussian")}


def apply_edit(mesh, args):
    """Returns (edited mesh, dict of what the edit reports)."""
    if args.edit == "smooth":
        filters = {"filters": [{"type": "cross_scale", "radius": args.smooth_radius}],
                   "solver": {"max_iterations": args.max_iterations, "reinitializations": 0}}
        result, report = formwork.process_curvature(mesh, filters)
        return result, {"sigma": report["sigma"], "iterations": report["iterations"],
                        "converged": report["converged"], "termination": report["termination"]}
    if args.edit == "area":
        setup = {"weights": {"conformal": 1.0, "areal": 0.0, "position": 1e-3},
                 "constraints": [{"type": "area", "name": "surface", "factor": args.area_factor,
                                  "patch": {"faces": list(range(mesh.num_faces))}}],
                 "solver": {"max_iterations": args.max_iterations}}
        result, report = formwork.deform(mesh, setup)
        area = report["constraints"][0]
        return result, {"area_target": area["target"], "area_achieved": area["achieved"],
                        "relative_error": area["relative_error"], "iterations": report["iterations"],
                        "converged": report["converged"], "termination": report["termination"]}
    return None, {}


def process(path, name, args, out):
    """One file: returns its report dict (status ok, skipped or failed)."""
    start = time.monotonic()
    entry = {"file": str(path), "name": name, "edit": args.edit}
    try:
        mesh = formwork.read_mesh(str(path))
        entry.update(vertices=mesh.num_vertices, faces=mesh.num_faces, genus=formwork.genus(mesh),
                     boundary_loops=len(formwork.boundary_loops(mesh)), area=formwork.surface_area(mesh))
        if args.max_vertices and mesh.num_vertices > args.max_vertices:
            entry.update(status="skipped", reason=f"{mesh.num_vertices} vertices > --max-vertices {args.max_vertices}")
            return entry
        entry["curvature_before"] = curvature_summary(mesh)
        edited, edit_report = apply_edit(mesh, args)
        entry["edit_report"] = edit_report
        if edited is not None:
            moved = np.linalg.norm(edited.vertices - mesh.vertices, axis=1)
            entry["curvature_after"] = curvature_summary(edited)
            entry["area_after"] = formwork.surface_area(edited)
            entry["max_displacement"] = float(moved.max())
            entry["mesh"] = str(out.write_mesh(f"{name}.{args.edit}.off", edited))
        entry["status"] = "ok"
    except (formwork.Error, ValueError, RuntimeError, OSError) as error:
        entry.update(status="failed", error=str(error))
    except Exception as error:  # noqa: BLE001: a batch keeps going; the report keeps the trace
        entry.update(status="failed", error=f"{type(error).__name__}: {error}",
                     traceback=traceback.format_exc())
    finally:
        entry["seconds"] = time.monotonic() - start
        out.write_json(f"{name}.json", entry, key=f"report:{name}")
    return entry


def key_number(entry):
    if entry["status"] != "ok":
        return entry.get("error") or entry.get("reason", "")
    before, after = entry["curvature_before"]["mean"], entry.get("curvature_after", {}).get("mean")
    text = f"H std {before['std']:.4g}"
    if after:
        text += f" -> {after['std']:.4g}"
    if "relative_error" in entry.get("edit_report", {}):
        text += f", area error {100 * entry['edit_report']['relative_error']:.3f}%"
    return text


def main(argv=None):
    args = parse_arguments(argv)
    folder = pathlib.Path(args.folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"--folder {folder} is not a folder")
    files = sorted({path for pattern in args.pattern for path in folder.glob(pattern) if path.is_file()})
    if not files:
        raise FileNotFoundError(f"no file in {folder} matches {', '.join(args.pattern)}")
    out = support.Output(args.out, inputs=files)
    start = time.monotonic()
    support.say(SCRIPT, f"{len(files)} files in {folder} ({', '.join(args.pattern)}), edit {args.edit}")
    entries = []
    for number, path in enumerate(files, 1):
        # Names keep subfolders apart when the pattern reaches into them (e.g. '**/*.off').
        name = str(path.relative_to(folder).with_suffix("")).replace("/", "__")
        entry = process(path, name, args, out)
        entries.append(entry)
        support.say(SCRIPT, f"[{number}/{len(files)}] {path.name}: {entry['status']} "
                            f"({entry['seconds']:.1f} s) {key_number(entry)}")

    counts = {status: sum(e["status"] == status for e in entries) for status in ("ok", "skipped", "failed")}
    summary = {
        "script": SCRIPT,
        "arguments": vars(args),
        "folder": str(folder),
        "files": len(entries),
        "counts": counts,
        "failed": [e["name"] for e in entries if e["status"] == "failed"],
        "entries": [{key: e.get(key) for key in ("name", "file", "status", "error", "reason", "vertices", "faces",
                                                 "seconds", "mesh")} | {"key_numbers": key_number(e)}
                    for e in entries],
        "seconds": time.monotonic() - start,
    }
    summary["summary"] = dict(counts, files=len(entries))
    out.write_json("summary.json", summary)
    lines = [f"# Batch over {folder} ({', '.join(args.pattern)}), edit {args.edit}", "",
             "| file | status | vertices | seconds | key numbers |", "|---|---|---|---|---|"]
    for e in entries:
        detail = key_number(e).replace("|", "/").replace("\n", " ")
        lines.append(f"| {e['name']} | {e['status']} | {e.get('vertices', '')} | {e['seconds']:.1f} | {detail} |")
    lines += ["", f"{counts['ok']} ok, {counts['skipped']} skipped, {counts['failed']} failed"]
    summary_md = out.path("summary.md")
    summary_md.write_text("\n".join(lines) + "\n")
    support.say(SCRIPT, f"{counts['ok']} ok, {counts['skipped']} skipped, {counts['failed']} failed; "
                        f"wrote {len(entries)} reports, {out.folder / 'summary.json'} and {summary_md}")
    return 1 if counts["failed"] else 0


if __name__ == "__main__":
    support.run_main(SCRIPT, lambda: main(sys.argv[1:]))
