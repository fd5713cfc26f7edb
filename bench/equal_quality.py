# SPDX-License-Identifier: MIT
"""The handle drags at equal quality: the first Gauss-Newton iteration whose cost F is at or
below the F of libigl's ARAP result (scored with formwork's energy by deformation_energy_at),
the solve time up to it, and ARAP's time next to it. Used by run_deformation_bench.sh.

The time to iteration k is the report's whole solve time minus the evaluate, assemble and
factor seconds of the iterations after k: the solver's set-up (building its evaluator, the
symbolic analysis) is counted, and so is the small per-iteration bookkeeping of the later
iterations, so it errs on the long side.

usage: python3 equal_quality.py REPORT.json ARAP_ENERGY.txt PEER_OUTPUT.txt [label]
  ARAP_ENERGY.txt: deformation_energy_at's output (its line "F <value>");
  PEER_OUTPUT.txt: peer_igl_arap.py's output (its "total <seconds> s")."""
import json
import re
import sys


def main():
    report_path, energy_path, peer_path = sys.argv[1:4]
    label = sys.argv[4] if len(sys.argv) > 4 else report_path
    with open(report_path) as stream:
        report = json.load(stream)
    with open(energy_path) as stream:
        arap_f = next(float(line.split()[1]) for line in stream if line.startswith("F "))
    with open(peer_path) as stream:
        peer = stream.read()
    match = re.search(r"precompute ([0-9.]+) s, (\d+) iterations ([0-9.]+) s, total ([0-9.]+) s", peer)
    if match is None:
        sys.exit(f"{peer_path}: no 'precompute ... total ... s' line from the peer")
    precompute, arap_iterations, arap_solve, arap_total = (
        float(match.group(1)), int(match.group(2)), float(match.group(3)), float(match.group(4)))

    rows = report["iterations_report"]
    split = [r["evaluate_seconds"] + r["assemble_seconds"] + r["factor_seconds"] for r in rows]
    reached = next((i for i, r in enumerate(rows) if r["cost"] <= arap_f), None)
    print(f"== {label} at ARAP's quality: ARAP ({arap_iterations} iterations) scores F {arap_f:.9g}; "
          f"ARAP precompute {precompute:.3f} + iterations {arap_solve:.3f} = {arap_total:.3f} s")
    if reached is None:
        print(f"formwork: not reached within {len(rows) - 1} iterations "
              f"(final F {report['final_cost']:.9g}, solve {report['seconds']:.3f} s)")
        return
    seconds = report["seconds"] - sum(split[reached + 1:])
    print(f"formwork: iteration {rows[reached]['iteration']}, F {rows[reached]['cost']:.9g}, "
          f"solve time to there {seconds:.3f} s = {seconds / arap_total:.2f} x ARAP's total "
          f"(iterations only, without the solver's set-up: {sum(split[:reached + 1]):.3f} s)")


if __name__ == "__main__":
    main()
