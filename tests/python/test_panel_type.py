# SPDX-License-Identifier: MIT
"""formwork.make_panel_type: panel types from the registry, fitted to points sampled from their
own canonical surfaces (plane, cylinder) in a random rigid placement, distances of points off
the panel, the Taylor cubic of a cylinder, and errors naming the type and the parameter."""
import numpy as np
import pytest

import formwork


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def place(points, rng):
    rotation = random_rotation(rng)
    return points @ rotation.T + rng.normal(size=3) * 5.0


def test_plane_fits_planar_points_exactly():
    rng = np.random.default_rng(1)
    plane = formwork.make_panel_type("panel.plane")
    assert plane.id == "panel.plane" and plane.num_shape_parameters == 0
    xy = rng.uniform(-1, 1, size=(40, 2))
    points = place(np.column_stack([xy, np.zeros(40)]), rng)
    fit = plane.fit(points)
    assert fit["shape"].shape == (0,)
    assert fit["frame"].shape == (4, 4)
    assert fit["rms_distance"] < 1e-9
    assert plane.distances(fit["shape"], fit["frame"], points).max() < 1e-9
    # A point 0.25 off the plane along its normal (the frame's z axis) is 0.25 away.
    normal = fit["frame"][:3, 2]
    off = points[:1] + 0.25 * normal
    assert plane.distances(fit["shape"], fit["frame"], off)[0] == pytest.approx(0.25, abs=1e-9)


def test_cylinder_recovers_its_radius():
    rng = np.random.default_rng(2)
    cylinder = formwork.make_panel_type("panel.cylinder")
    assert cylinder.num_shape_parameters == 1 and not cylinder.uses_centering
    # A patch of a cylinder of radius 3 about the y axis (the canonical frame of panel.cylinder).
    angle = rng.uniform(-0.4, 0.4, 60)
    y = rng.uniform(-1, 1, 60)
    canonical = np.column_stack([3 * np.sin(angle), y, 3 - 3 * np.cos(angle)])
    points = place(canonical, rng)
    fit = cylinder.fit(points)
    print("cylinder fit:", fit["shape"], fit["rms_distance"])
    assert fit["shape"][0] == pytest.approx(3.0, rel=1e-4)
    assert fit["rms_distance"] < 1e-6
    assert cylinder.distances(fit["shape"], fit["frame"], points).max() < 1e-5
    # Taylor cubic of the canonical cylinder at its origin: z = x^2 / (2 R), nothing in y.
    cubic = cylinder.taylor_cubic([3.0])
    assert cubic["a"] == pytest.approx(1 / 6, rel=1e-9) and cubic["b"] == pytest.approx(0, abs=1e-12)
    point, normal = cylinder.closest_point([3.0], [0.0, 0.5, -1.0])
    assert np.allclose(point, [0, 0.5, 0], atol=1e-9) and np.allclose(np.abs(normal), [0, 0, 1], atol=1e-9)


def test_every_registered_type_fits_a_gentle_patch():
    rng = np.random.default_rng(3)
    xy = rng.uniform(-1, 1, size=(80, 2))
    heights = 0.05 * xy[:, 0] ** 2 + 0.03 * xy[:, 1] ** 2
    points = np.column_stack([xy, heights])
    for listed in formwork.panel_types():
        panel = formwork.make_panel_type(listed["id"])
        assert panel.__doc__.startswith(listed["label"]), panel.__doc__[:80]
        fit = panel.fit(points)
        assert panel.is_valid_shape(fit["shape"])
        distances = panel.distances(fit["shape"], fit["frame"], points)
        rms = float(np.sqrt(np.mean(distances ** 2)))
        print(f"{listed['id']}: shape {np.round(fit['shape'], 4)}, rms {rms:.2e} (fit says {fit['rms_distance']:.2e})")
        # The reported rms is the rms of the distances this binding measures.
        assert rms == pytest.approx(fit["rms_distance"], rel=1e-3, abs=1e-9)
        assert rms < 0.02  # planes miss the curvature (heights up to 0.08), the rest follow it


def test_errors_name_the_type_and_parameter():
    with pytest.raises(formwork.Error, match="panel.cone"):
        formwork.make_panel_type("panel.cone")
    with pytest.raises(formwork.Error, match=r"panel\.cylinder.*'stiffness'"):
        formwork.make_panel_type("panel.cylinder", stiffness=2.0)
    cylinder = formwork.make_panel_type("panel.cylinder")
    with pytest.raises(formwork.Error, match="shape: has 2 values, the type has 1 shape parameters"):
        cylinder.taylor_cubic([1.0, 2.0])
    with pytest.raises(formwork.Error, match="shape: not a valid shape"):
        cylinder.closest_point([-1.0], [0, 0, 0])
    with pytest.raises(formwork.Error, match="points: every coordinate must be finite"):
        cylinder.fit([[0, 0, 0], [1, 0, 0], [0, 1, np.nan], [1, 1, 0]])
    with pytest.raises(formwork.Error, match="points"):
        cylinder.fit(np.zeros((5, 2)))
    with pytest.raises(formwork.Error, match="frame: expected a 4 x 4 rigid motion"):
        cylinder.distances([1.0], 2 * np.eye(4), np.zeros((1, 3)))
    with pytest.raises(formwork.Error):
        cylinder.fit(np.zeros((10, 3)))  # coincident points determine no panel
    assert not cylinder.is_valid_shape([0.0])
    assert "mold_cost" in cylinder.parameters
    assert repr(cylinder).startswith("formwork.make_panel_type('panel.cylinder'")
