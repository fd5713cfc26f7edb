# SPDX-License-Identifier: MIT
"""Hypar paneling: panel a hyperbolic-paraboloid roof with reused molds.

Paneling of architectural freeform surfaces (thesis chapter 4): the design is the generated
hyperbolic-paraboloid roof of scripts/make_panel_design.py (imported, not copied): z = 6
((x/30)^2 - (y/20)^2) over 60 x 40 m, a layout of iso-parameter lines respaced to --panel-size
metres (651 panels at 2 m), glass costs, thresholds 6 mm divergence and 3 degrees kink. Every
panel is exactly a paraboloid patch, so paraboloid molds can reach zero divergence; the
optimization (set cover over a mold depot, Gauss-Newton on molds, placements and the curve
network, 4.3) looks for the cheapest mix of plane, cylinder, paraboloid, torus and cubic molds
that meets the thresholds. Give --design to panel your own design file (docs/paneling.md).

Outputs in --out: design/ (the generated design: hypar.json, the layout and reference OBJs),
result/ (what `formwork panel --out` writes: report.json, panels.obj + panels.mtl and, unless
--no-render, panels.png coloured by panel type and mold_reuse.png, Fig. 4.10), and report.json
(the totals: panels, molds, cost, by type, largest divergence and kink, the share of panels
within the thresholds).

Run:
    PYTHONPATH=build/python python3.11 resources/sessions/hypar_paneling.py --out out/hypar_panels
    xvfb-run -a -s '-screen 0 1280x800x24' build/bin/formwork run resources/sessions/hypar_paneling.py --panel-size 4
"""
import argparse
import os
import sys
import time

import formwork
import example_support as support

SCRIPT = "hypar_paneling"
TOTALS = ("panels", "molds", "cost", "mold_cost", "panel_cost", "by_type", "max_divergence_mm",
          "max_kink_deg", "within_thresholds_pct", "custom_molds", "seconds")


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--out", default="out/hypar_paneling", help="output folder (out/hypar_paneling)")
    parser.add_argument("--design", help="your own design file; default: the generated hypar")
    parser.add_argument("--panel-size", type=float, default=2.0,
                        help="generated design: panel edge in metres (2: 651 panels; 6: 70)")
    parser.add_argument("--mode", default="full", choices=("full", "single-discrete", "greedy"),
                        help="paneling mode (full; see docs/paneling.md)")
    parser.add_argument("--threads", type=int, default=2, help="worker threads (2)")
    support.add_render_argument(parser)
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_arguments(argv)
    out = support.Output(args.out, inputs=[args.design])
    start = time.monotonic()
    design_info = None
    if args.design:
        design_path = args.design
    else:
        maker = support.load_script("make_panel_design")
        support.say(SCRIPT, f"generating the hypar design, panels of {args.panel_size:g} m "
                            "(scripts/make_panel_design.py)")
        design_info = maker.make_design("hypar", out.folder / "design", panel_size=args.panel_size, force=True)
        design_path = design_info["paths"]["design"]
        out.written["design"] = design_path
        support.say(SCRIPT, f"{design_info['panels']} panels, {design_info['reference_vertices']} reference vertices")
    out.add_input(design_path)

    def progress(step):
        support.say(SCRIPT, f"  {step.get('stage', '?')} (iteration {step.get('iteration', 0)}): "
                            f"{step.get('divergence_mm', float('nan')):.1f} mm / {step.get('kink_deg', float('nan')):.1f} deg, "
                            f"cost {step.get('cost', float('nan')):.1f}, {step.get('molds', 0)} molds")
        return True

    result_dir = out.path("result", "result")
    support.say(SCRIPT, f"paneling {design_path} (formwork.panel, mode {args.mode})")
    paneling = formwork.panel(design_path, mode=args.mode, threads=args.threads, progress=progress,
                              out=str(result_dir), render=not args.no_render, overwrite=True)
    totals = {key: paneling[key] for key in TOTALS if key in paneling}
    support.say(SCRIPT, f"{totals.get('panels')} panels, {totals.get('molds')} molds, cost {totals.get('cost', 0):.1f}, "
                        f"{totals.get('within_thresholds_pct', 0):.1f}% within the thresholds "
                        f"(max {totals.get('max_divergence_mm', 0):.2f} mm, {totals.get('max_kink_deg', 0):.2f} deg)")
    files = {name: str(result_dir / name) for name in ("report.json", "panels.obj", "panels.mtl")}
    if not args.no_render:
        files.update({name: str(result_dir / name) for name in ("panels.png", "mold_reuse.png")})
    missing = [path for path in files.values() if not os.path.exists(path)]
    if missing:
        raise RuntimeError(f"formwork.panel did not write {', '.join(missing)}")

    report = {
        "script": SCRIPT,
        "thesis": "chapter 4 (paneling: mold depot by set cover 4.3.2, continuous step 4.3.1, 4.3.3)",
        "arguments": vars(args),
        "design": design_info,
        "design_path": design_path,
        "mode": paneling.get("mode", args.mode),
        "selected": paneling.get("selected"),
        "thresholds": paneling.get("thresholds"),
        "totals": totals,
        "files": files,
        "seconds": time.monotonic() - start,
    }
    report["summary"] = {key: totals.get(key) for key in
                         ("panels", "molds", "cost", "within_thresholds_pct", "max_divergence_mm", "max_kink_deg")}
    report["outputs"] = dict(out.written, **files, report=str(out.folder / "report.json"))
    out.write_json("report.json", report)
    support.say(SCRIPT, f"wrote {result_dir}/ and {out.folder / 'report.json'}")
    return 0


if __name__ == "__main__":
    support.run_main(SCRIPT, lambda: main(sys.argv[1:]))
