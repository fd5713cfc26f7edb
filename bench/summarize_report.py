# SPDX-License-Identifier: MIT
"""Prints the per-iteration time split of a `formwork deform --report` file: for each
iteration the cost, step size and the seconds spent evaluating (residuals and Jacobians, line
search included), assembling (J^T f and J^T J) and factorizing (CHOLMOD analysis, numeric
factorization, solves); then the totals and the constraints' outcomes. Used by
run_deformation_bench.sh; the numbers it prints are the ones BENCHMARKS.md quotes.

usage: python3 summarize_report.py REPORT.json [label]"""
import json
import sys


def main():
    path = sys.argv[1]
    label = sys.argv[2] if len(sys.argv) > 2 else path
    with open(path) as stream:
        report = json.load(stream)
    rows = report["iterations_report"]
    print(f"== {label}: {report['minimizer']}, {report['iterations']} iterations, "
          f"termination {report['termination']}, converged {report['converged']}")
    print(f"{'it':>3} {'cost':>12} {'step':>7} {'evaluate s':>10} {'assemble s':>10} {'factor s':>9} {'cumul. s':>9}")
    cumulative = 0.0
    for r in rows:
        cumulative += r["evaluate_seconds"] + r["assemble_seconds"] + r["factor_seconds"]
        print(f"{r['iteration']:>3} {r['cost']:>12.6g} {r['step_size']:>7.4g} "
              f"{r['evaluate_seconds']:>10.4f} {r['assemble_seconds']:>10.4f} {r['factor_seconds']:>9.4f} "
              f"{cumulative:>9.3f}")
    evaluate = sum(r["evaluate_seconds"] for r in rows)
    assemble = sum(r["assemble_seconds"] for r in rows)
    factor = sum(r["factor_seconds"] for r in rows)
    steps = max(1, len(rows) - 1)
    print(f"totals: solve {report['seconds']:.3f} s = evaluate {evaluate:.3f} + assemble {assemble:.3f} "
          f"+ factor {factor:.3f} (+ bookkeeping); per step: evaluate {evaluate / steps:.4f}, "
          f"assemble {assemble / steps:.4f}, factor {factor / steps:.4f} s; "
          f"symbolic analyses {report.get('symbolic_factorizations')}")
    print(f"cost: initial {report['initial_cost']:.6g}, final {report['final_cost']:.6g}")
    for c in report["constraints"]:
        print(f"constraint {c['label']} ({c['type']}): initial {c['initial']}, target {c['target']}, "
              f"achieved {c['achieved']}, relative error {c['relative_error']}")


if __name__ == "__main__":
    main()
