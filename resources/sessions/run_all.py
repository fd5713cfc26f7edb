# SPDX-License-Identifier: MIT
"""Runs every example script of resources/sessions/ into one output folder, with a summary.

Each example writes into its own subfolder of --out (vase_rim_length/, fandisk_bend/, ...);
its output is streamed with the script's name in front and kept in <subfolder>/log.txt. At the
end a table (script, status, seconds, key numbers from each report's "summary") is printed and
written as summary.json and summary.md. Exit code 1 if any script failed.

--quick gives every script small arguments (a coarse vase, few solver steps, a coarse photo
triangulation, a 6 m hypar layout, three meshes in the batch) so the whole run takes about a
minute; CI and tests/examples use it. --formwork PATH runs each script through
`PATH run SCRIPT ARGS` (the embedded interpreter) instead of this Python.

Run (renders need a display):
    xvfb-run -a -s '-screen 0 1280x800x24' env PYTHONPATH=build/python python3.11 resources/sessions/run_all.py --out out/examples
    PYTHONPATH=build/python python3.11 resources/sessions/run_all.py --quick --no-render --out /tmp/examples
    build/bin/formwork run resources/sessions/run_all.py --quick --formwork build/bin/formwork
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import time

import formwork
import example_support as support

SCRIPT = "run_all"
# Batch meshes of the runner: small ones of different kinds (closed, open, higher genus).
BATCH_MESHES = ("cactus.off", "mushroom.off", "elephant.off", "plane.off", "knot.off")

# (script, arguments, arguments with --quick); renders are added unless --no-render.
EXAMPLES = (
    ("vase_rim_length", [], ["--rings", "10", "--segments", "20"]),
    ("fandisk_bend", [], ["--max-iterations", "8"]),
    ("bunny_curvature_clamp", [], ["--max-iterations", "4", "--reinitializations", "0"]),
    ("photo_straighten", [], ["--max-edge-px", "40"]),
    ("hypar_paneling", ["--panel-size", "4"], ["--panel-size", "6", "--mode", "single-discrete"]),
    ("batch_folder", [arg for mesh in BATCH_MESHES for arg in ("--pattern", mesh)],
     [arg for mesh in BATCH_MESHES[:3] for arg in ("--pattern", mesh)] + ["--max-iterations", "5"]),
)
RENDERING = {"vase_rim_length", "fandisk_bend", "bunny_curvature_clamp", "hypar_paneling"}


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--out", default="out/examples", help="output folder (out/examples)")
    parser.add_argument("--quick", action="store_true", help="small arguments, about a minute in all")
    parser.add_argument("--only", action="append", choices=[name for name, _, _ in EXAMPLES],
                        help="run only this example (repeatable)")
    parser.add_argument("--formwork", help="run each script through `FORMWORK run` (the CLI's embedded Python)")
    parser.add_argument("--python", default=sys.executable,
                        help="Python that runs the scripts otherwise (this one)")
    support.add_render_argument(parser)
    args = parser.parse_args(argv)
    if args.formwork:
        args.formwork = os.path.abspath(args.formwork)
        if not os.access(args.formwork, os.X_OK):
            parser.error(f"--formwork {args.formwork} is not an executable")
    return args


def key_numbers(summary):
    """The report's summary dict as one short line: name=value, numbers to 4 digits."""
    parts = []
    for key, value in (summary or {}).items():
        if isinstance(value, float):
            value = f"{value:.4g}"
        parts.append(f"{key}={value}")
    return ", ".join(parts)


def run_one(name, arguments, args, out):
    folder = out / name
    folder.mkdir(parents=True, exist_ok=True)
    script = support.HERE / f"{name}.py"
    command = ([args.formwork, "run", str(script)] if args.formwork else [args.python, str(script)])
    command += arguments + ["--out", str(folder)]
    if args.no_render and name in RENDERING:
        command.append("--no-render")
    env = dict(os.environ)
    # The scripts import the same formwork package as this runner.
    package_root = str(pathlib.Path(formwork.__file__).resolve().parent.parent)
    env["PYTHONPATH"] = os.pathsep.join([package_root] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    support.say(SCRIPT, f"== {name}: {' '.join(command)}")
    start = time.monotonic()
    with open(folder / "log.txt", "w") as log:
        process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        for line in process.stdout:
            log.write(line)
            print(f"  [{name}] {line}", end="", flush=True)
        code = process.wait()
    seconds = time.monotonic() - start
    report_path = folder / ("summary.json" if name == "batch_folder" else "report.json")
    summary, problem = None, None
    try:
        with open(report_path) as f:
            summary = json.load(f).get("summary")
    except (OSError, ValueError) as error:
        problem = f"no report: {error}"
    status = "ok" if code == 0 and summary is not None else "failed"
    row = {"script": name, "status": status, "exit_code": code, "seconds": round(seconds, 2),
           "key_numbers": summary, "folder": str(folder), "log": str(folder / "log.txt"),
           "command": command}
    if problem:
        row["problem"] = problem
    return row


def write_summary(out, rows, args):
    total = sum(row["seconds"] for row in rows)
    data = {"scripts": rows, "failed": [r["script"] for r in rows if r["status"] != "ok"],
            "seconds": round(total, 2), "quick": args.quick, "render": not args.no_render,
            "via": "formwork run" if args.formwork else "python", "formwork_version": formwork.__version__}
    (out / "summary.json").write_text(json.dumps(support.to_json(data), indent=2) + "\n")
    lines = ["| script | status | seconds | key numbers |", "|---|---|---|---|"]
    for row in rows:
        lines.append(f"| {row['script']} | {row['status']} | {row['seconds']:.1f} | "
                     f"{key_numbers(row['key_numbers']) or row.get('problem', '')} |")
    table = "\n".join(lines)
    (out / "summary.md").write_text(f"# Example scripts ({'quick' if args.quick else 'default'} arguments)\n\n"
                                    f"{table}\n\nTotal {total:.1f} s. Outputs: one subfolder per script.\n")
    return table


def main(argv=None):
    args = parse_arguments(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name, default, quick in EXAMPLES:
        if args.only and name not in args.only:
            continue
        rows.append(run_one(name, quick if args.quick else default, args, out))
        support.say(SCRIPT, f"== {name}: {rows[-1]['status']} in {rows[-1]['seconds']:.1f} s")
    table = write_summary(out, rows, args)
    print("\n" + table + "\n", flush=True)
    failed = [row["script"] for row in rows if row["status"] != "ok"]
    support.say(SCRIPT, f"{len(rows) - len(failed)} of {len(rows)} ok; wrote {out / 'summary.json'} and "
                        f"{out / 'summary.md'}" + (f"; FAILED: {', '.join(failed)}" if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    support.run_main(SCRIPT, lambda: main(sys.argv[1:]))
