# SPDX-License-Identifier: MIT
"""formwork.deform: the constraints-file dict from Python, numpy in and out, progress and
cancellation, errors naming the entry."""
import math

import numpy as np
import pytest

import formwork


def equator_setup(factor, **solver):
    return {
        "weights": {"conformal": 1.0, "areal": 1e-5, "position": 0.001},
        "constraints": [{"type": "length", "name": "equator", "factor": factor,
                         "path": {"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}}],
        "solver": {"max_iterations": 100, **solver},
    }


def test_deform_shortens_the_equator():
    sphere = formwork.icosphere(1.0, 3)
    deformed, report = formwork.deform(sphere, equator_setup(0.75))
    assert isinstance(deformed.vertices, np.ndarray) and deformed.vertices.shape == sphere.vertices.shape
    assert np.isfinite(deformed.vertices).all()
    constraint = report["constraints"][0]
    assert constraint["type"] == "length"
    assert constraint["initial"] == pytest.approx(2 * math.pi, rel=0.01)
    assert constraint["target"] == pytest.approx(0.75 * constraint["initial"])
    assert constraint["relative_error"] < 0.02
    assert report["final_cost"] < report["initial_cost"]
    assert report["minimizer"] == "gauss_newton"
    # The input mesh is untouched.
    assert np.allclose(np.linalg.norm(sphere.vertices, axis=1), 1.0)


def test_progress_reports_and_cancels():
    sphere = formwork.icosphere(1.0, 2)
    seen = []

    def progress(report):
        seen.append(report["iteration"])
        return len(seen) < 2

    deformed, report = formwork.deform(sphere, equator_setup(0.5), progress)
    assert report["termination"] == "cancelled"
    assert seen == [0, 1]
    assert np.isfinite(deformed.vertices).all()


def test_exception_in_progress_propagates():
    def progress(report):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        formwork.deform(formwork.icosphere(1.0, 1), equator_setup(0.5), progress)


def test_setup_errors_name_the_entry():
    sphere = formwork.icosphere(1.0, 1)
    with pytest.raises(formwork.Error, match=r"setup: constraints\[0\]\.type: unknown constraint type 'lenght'"):
        formwork.deform(sphere, {"constraints": [{"type": "lenght"}]})
