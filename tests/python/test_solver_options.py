# SPDX-License-Identifier: MIT
"""formwork.SolverOptions: every field of the C++ SolverOptions as a checked attribute, and the
options argument of deform() and minimize()."""
import math
import pickle

import numpy as np
import pytest

import formwork

FIELDS = ["minimizer", "max_iterations", "gradient_tolerance", "step_tolerance", "function_tolerance",
          "reuse_factorization", "linear_tolerance", "max_linear_iterations", "linear_solver",
          "sparsified_cg_tolerance", "sparsified_cg_max_iterations", "num_threads"]


def equator_setup(factor, **solver):
    return {
        "weights": {"conformal": 1.0, "areal": 1e-5, "position": 0.001},
        "constraints": [{"type": "length", "factor": factor,
                         "path": {"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}}],
        "solver": solver,
    }


def test_defaults_are_the_cpp_defaults():
    options = formwork.SolverOptions()
    assert list(options.to_dict()) == FIELDS
    assert options.to_dict() == {
        "minimizer": "gauss_newton", "max_iterations": 50, "gradient_tolerance": 1e-10,
        "step_tolerance": 1e-12, "function_tolerance": 1e-12, "reuse_factorization": True,
        "linear_tolerance": 1e-3, "max_linear_iterations": 20, "linear_solver": "cholesky",
        "sparsified_cg_tolerance": 1e-2, "sparsified_cg_max_iterations": 50, "num_threads": 2}
    deformation = formwork.SolverOptions.for_deformation()
    assert deformation.function_tolerance == 1e-7
    assert deformation != options
    assert deformation == formwork.SolverOptions(function_tolerance=1e-7)


def test_fields_are_set_by_keyword_and_by_attribute():
    options = formwork.SolverOptions(minimizer="levenberg_marquardt", max_iterations=np.int64(7),
                                     function_tolerance=0)
    options.num_threads = 1
    options.reuse_factorization = False
    options.gradient_tolerance = 1e-8
    options.linear_solver = "sparsified_cg"
    assert options.to_dict() == {
        "minimizer": "levenberg_marquardt", "max_iterations": 7, "gradient_tolerance": 1e-8,
        "step_tolerance": 1e-12, "function_tolerance": 0.0, "reuse_factorization": False,
        "linear_tolerance": 1e-3, "max_linear_iterations": 20, "linear_solver": "sparsified_cg",
        "sparsified_cg_tolerance": 1e-2, "sparsified_cg_max_iterations": 50, "num_threads": 1}
    assert type(options.function_tolerance) is float and type(options.max_iterations) is int
    assert "minimizer='levenberg_marquardt'" in repr(options) and "max_iterations=7" in repr(options)
    assert pickle.loads(pickle.dumps(options)) == options


@pytest.mark.parametrize("field, value, message", [
    ("max_iterations", -1, "must be >= 0, got -1"),
    ("max_iterations", True, "expected an int, got bool True"),
    ("max_iterations", 3.0, "expected an int, got float 3.0"),
    ("max_iterations", "3", "expected an int, got str '3'"),
    ("max_iterations", 2**40, "1099511627776 is out of range for an int"),
    ("max_iterations", 2**70, "1180591620717411303424 is out of range for an int"),
    ("num_threads", 0, "must be >= 1, got 0"),
    ("max_linear_iterations", 0, "must be >= 1, got 0"),
    ("gradient_tolerance", -1e-3, "must be a finite number >= 0, got -0.001"),
    ("step_tolerance", math.inf, "must be a finite number >= 0, got inf"),
    ("function_tolerance", math.nan, "must be a finite number >= 0, got nan"),
    ("function_tolerance", False, "expected a number, got bool False"),
    ("function_tolerance", "1e-3", "expected a number, got str '1e-3'"),
    ("linear_tolerance", 1.0, r"must be in \(0, 1\), got 1"),
    ("sparsified_cg_tolerance", 0.0, r"must be in \(0, 1\), got 0"),
    ("sparsified_cg_max_iterations", 0, "must be >= 1, got 0"),
    ("linear_solver", "lu", "expected \"cholesky\" or \"sparsified_cg\", got 'lu'"),
    ("reuse_factorization", 1, "expected True or False, got int 1"),
    ("minimizer", "newton", "expected \"gauss_newton\" or \"levenberg_marquardt\", got 'newton'"),
    ("minimizer", 0, "expected \"gauss_newton\" or \"levenberg_marquardt\", got 0"),
])
def test_invalid_values_name_the_field_and_leave_the_object_unchanged(field, value, message):
    options = formwork.SolverOptions()
    before = options.to_dict()
    with pytest.raises(formwork.Error, match=f"SolverOptions.{field}: {message}"):
        setattr(options, field, value)
    assert options.to_dict() == before
    with pytest.raises(formwork.Error, match=f"SolverOptions.{field}: {message}"):
        formwork.SolverOptions(**{field: value})


def test_unknown_field_is_refused():
    with pytest.raises(formwork.Error, match=r"SolverOptions: unknown option 'max_iteration' \(known: minimizer, max_iterations,"):
        formwork.SolverOptions(max_iteration=3)
    with pytest.raises(AttributeError):
        formwork.SolverOptions().max_iteration = 3


def test_deform_options_replace_the_setup_solver_entry():
    sphere = formwork.icosphere(1.0, 2)
    setup = equator_setup(0.75, max_iterations=40)
    # The old call keeps working and follows the setup's entry.
    _, report = formwork.deform(sphere, setup)
    assert report["minimizer"] == "gauss_newton" and report["iterations"] >= 2
    _, limited = formwork.deform(sphere, setup, options=formwork.SolverOptions.for_deformation(max_iterations=1))
    assert limited["iterations"] == 1 and limited["termination"] == "max_iterations"
    _, lm = formwork.deform(sphere, setup, options=formwork.SolverOptions(minimizer="levenberg_marquardt", max_iterations=5))
    assert lm["minimizer"] == "levenberg_marquardt" and lm["iterations"] <= 5
    with pytest.raises(formwork.Error, match="options: expected a formwork.SolverOptions or None, got dict"):
        formwork.deform(sphere, setup, options={"max_iterations": 3})


def test_minimize_uses_the_options_and_reports_the_summary():
    sphere = formwork.icosphere(1.0, 2)
    path = formwork.plane_section(sphere, [0, 0, 0], [0, 0, 1])
    terms = [formwork.make_energy("energy.conformal"), formwork.make_energy("energy.areal"),
             (formwork.make_energy("energy.length"), {"path": path, "factor": 0.8})]
    _, report = formwork.minimize(sphere, terms, options=formwork.SolverOptions(max_iterations=2, num_threads=1))
    assert report["iterations"] == 2 and report["termination"] == "max_iterations"
    assert [r["iteration"] for r in report["iterations_report"]] == [0, 1, 2]
    last = report["iterations_report"][-1]
    assert last["cost"] == pytest.approx(report["final_cost"], rel=1e-12)
    assert set(last["block_energies"]) == {"terms[0] (energy.conformal)", "terms[1] (energy.areal)",
                                           "terms[2] (energy.length)"}
    assert sum(last["block_energies"].values()) == pytest.approx(report["final_cost"], rel=1e-9)
    for key in ("converged", "initial_cost", "seconds", "minimizer", "symbolic_factorizations",
                "numeric_factorizations"):
        assert key in report
