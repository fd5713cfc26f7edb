# SPDX-License-Identifier: MIT
"""formwork.process_curvature: curvature-domain processing (thesis 3.6) from Python with the
filters file's document as a dict; sigma (3.23) in the report; errors name the entry."""
import numpy as np
import pytest

import formwork


def test_sphere_grows_towards_halved_curvature():
    # kappa1,2 -> kappa / 2 on a sphere of radius 0.5: the exact answer is a sphere of radius 1.
    sphere = formwork.icosphere(0.5, 2)
    mesh, report = formwork.process_curvature(sphere, {
        "filters": [{"type": "scale", "kappa1": 0.5, "kappa2": 0.5}],
        "solver": {"reinitializations": 2}})
    assert isinstance(mesh, formwork.Mesh) and mesh.num_vertices == sphere.num_vertices
    # Up to three solves; a re-initialization round that does not raise sigma ends them.
    assert 1 <= report["kept_solves"] <= report["solves"] <= 3
    assert report["sigma"] > 0.9
    radii = np.linalg.norm(mesh.vertices - mesh.vertices.mean(axis=0), axis=1)
    assert np.median(radii) > 0.8
    layer = report["layers"][0]
    assert layer["target"]["kappa1"]["mean"] == pytest.approx(layer["original"]["kappa1"]["mean"] / 2)


def test_errors_name_the_entry():
    sphere = formwork.icosphere(0.5, 1)
    with pytest.raises(formwork.Error, match=r"filters: filters\[0\]\.type: unknown filter type 'blur'"):
        formwork.process_curvature(sphere, {"filters": [{"type": "blur"}]})


def test_progress_can_cancel():
    sphere = formwork.icosphere(0.5, 2)
    seen = []

    def progress(report):
        seen.append(report["iteration"])
        return len(seen) < 2

    mesh, report = formwork.process_curvature(
        sphere, {"filters": [{"type": "constant", "value": 1.0}]}, progress)
    assert report["termination"] == "cancelled"
    assert len(seen) == 2
