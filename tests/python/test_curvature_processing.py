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


def test_bound_clamp_targets_and_reconstruction():
    # A sphere of radius 0.5 (kappa = 2): a bound clamp [1, inf] leaves every curvature free in
    # [1, its value]; [-inf, 1.5] pins every one at 1.5, where the bound clamp is the plain one.
    sphere = formwork.icosphere(0.5, 2)
    (plain,) = formwork.curvature_targets(sphere, {"filters": []})
    (free,) = formwork.curvature_targets(sphere, {"filters": [{"type": "clamp", "min": 1, "as_bound": True}]})
    assert np.all(free["kappa1"] == 1) and np.all(free["kappa2"] == 1)
    assert np.array_equal(free["kappa1_upper"], plain["kappa1"])
    assert np.array_equal(free["kappa2_upper"], plain["kappa2"])
    clamp = {"type": "clamp", "max": 1.5}
    pinned_mesh, pinned = formwork.process_curvature(sphere, {"filters": [dict(clamp, as_bound=True)]})
    point_mesh, point = formwork.process_curvature(sphere, {"filters": [clamp]})
    assert pinned["sigma"] > 0.9
    assert pinned["sigma"] == point["sigma"]
    assert np.array_equal(pinned_mesh.vertices, point_mesh.vertices)
    layer = pinned["layers"][0]
    assert layer["target_upper"]["kappa1"]["max"] == 1.5 and layer["target_lower"]["kappa2"]["min"] == 1.5
    assert "target_upper" not in point["layers"][0]
    with pytest.raises(formwork.Error, match=r"filters\[1\]: comes after filters\[0\] \(clamp\), a clamp with as_bound"):
        formwork.process_curvature(sphere, {"filters": [dict(clamp, as_bound=True), {"type": "scale", "kappa1": 2}]})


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
