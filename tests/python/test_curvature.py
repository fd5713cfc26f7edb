# SPDX-License-Identifier: MIT
"""formwork.curvature: the per-vertex curvature field from Python, on analytic fixtures, a mesh
with an isolated vertex, and fandisk against `formwork curvature --json` (same statistics)."""
import math

import numpy as np
import pytest

import formwork

KEYS = ("kappa1", "kappa2", "mean", "gaussian", "direction1", "direction2", "flags")


def test_sphere_has_both_curvatures_two():
    sphere = formwork.icosphere(0.5, 4)
    field = formwork.curvature(sphere, scale=2.0)
    assert set(field) == set(KEYS)
    n = sphere.num_vertices
    for key in ("kappa1", "kappa2", "mean", "gaussian", "flags"):
        assert field[key].shape == (n,), key
    assert field["direction1"].shape == (n, 3) and field["direction2"].shape == (n, 3)
    assert field["flags"].dtype.kind == "i"
    assert np.median(np.abs(field["kappa1"] - 2)) < 0.02
    assert np.median(np.abs(field["kappa2"] - 2)) < 0.02
    np.testing.assert_allclose(field["mean"], (field["kappa1"] + field["kappa2"]) / 2, rtol=1e-15)
    np.testing.assert_allclose(field["gaussian"], field["kappa1"] * field["kappa2"], rtol=1e-15)
    assert np.median(np.abs(field["gaussian"] - 4)) < 0.08
    # Principal directions: unit, orthogonal, tangent to the sphere.
    radial = sphere.vertices / np.linalg.norm(sphere.vertices, axis=1)[:, None]
    for key in ("direction1", "direction2"):
        np.testing.assert_allclose(np.linalg.norm(field[key], axis=1), 1, atol=1e-9)
        assert np.max(np.abs(np.sum(field[key] * radial, axis=1))) < 0.03
    assert np.max(np.abs(np.sum(field["direction1"] * field["direction2"], axis=1))) < 1e-9
    assert not np.any(field["flags"] & ~4)  # no boundary, isolated or degenerate vertex


def test_cylinder_and_scale_invariance():
    cylinder = formwork.cylinder(1.0, 4.0, 61, 96)
    field = formwork.curvature(cylinder, scale=2.0)
    interior = (field["flags"] & 1) == 0
    assert interior.sum() > cylinder.num_vertices / 2
    np.testing.assert_allclose(field["kappa1"][interior], 1.0, atol=0.02)
    np.testing.assert_allclose(field["kappa2"][interior], 0.0, atol=0.02)
    # Rim vertices are flagged: their regions miss the creases beyond the boundary.
    assert (~interior).sum() > 0
    scaled = formwork.Mesh(cylinder.vertices * 1000.0, cylinder.faces)
    big = formwork.curvature(scaled, scale=2.0)
    np.testing.assert_allclose(big["kappa1"] * 1000.0, field["kappa1"], rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(big["flags"], field["flags"])


def test_isolated_vertex_is_flagged_never_nan():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.3], [5, 5, 5]], dtype=float)
    faces = np.array([[0, 1, 2], [1, 3, 2]])
    mesh = formwork.Mesh(vertices, faces)
    for scale in (0.0, 1.0, 3.0):
        for neighbourhood in ("ball", "ball-unconnected", "rings"):
            field = formwork.curvature(mesh, scale=scale, neighbourhood=neighbourhood)
            for key in KEYS:
                assert np.all(np.isfinite(field[key])), (key, scale, neighbourhood)
            assert field["flags"][4] == 2
            assert field["kappa1"][4] == 0 and field["kappa2"][4] == 0
            assert np.all(field["flags"][:4] & 1)  # every face touches the boundary


def test_bad_arguments_raise_formwork_error():
    sphere = formwork.icosphere(1.0, 1)
    with pytest.raises(formwork.Error, match="scale"):
        formwork.curvature(sphere, scale=-1.0)
    with pytest.raises(formwork.Error, match="neighbourhood"):
        formwork.curvature(sphere, neighbourhood="sphere")


def test_fandisk_statistics_match_the_cli(mesh_dir, cli_json):
    path = mesh_dir / "fandisk.off"
    field = formwork.curvature(formwork.read_mesh(str(path)), scale=2.0)
    report = cli_json("curvature", path, "--scale", "2")
    for key in ("kappa1", "kappa2", "mean", "gaussian"):
        values = field[key]
        summary = report[key]
        assert summary["count"] == values.size
        assert summary["min"] == pytest.approx(values.min(), rel=1e-12, abs=1e-12)
        assert summary["max"] == pytest.approx(values.max(), rel=1e-12, abs=1e-12)
        assert summary["mean"] == pytest.approx(values.mean(), rel=1e-9, abs=1e-12)
        # The CLI's percentiles interpolate like numpy's default.
        for name, q in (("p01", 1), ("p05", 5), ("p50", 50), ("p95", 95), ("p99", 99)):
            assert summary[name] == pytest.approx(np.percentile(values, q), rel=1e-9, abs=1e-12)
    assert report["flags"]["low_valence"] == int(np.count_nonzero(field["flags"] & 4))
    assert math.isfinite(report["one_ring_radius"]) and report["one_ring_radius"] > 0
