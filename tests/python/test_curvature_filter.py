# SPDX-License-Identifier: MIT
"""formwork.curvature_targets: the filtered curvature targets of each layer (thesis 3.6) on a
sphere with known curvature, and errors naming the entry."""
import numpy as np
import pytest

import formwork


def test_sphere_targets_follow_the_filters():
    # A sphere of radius 0.5: kappa1 = kappa2 = 2 up to the discretization.
    sphere = formwork.icosphere(0.5, 3)
    (plain,) = formwork.curvature_targets(sphere, {"filters": []})
    assert plain["radius"] == 0 and plain["kappa1"].shape == (sphere.num_vertices,)
    assert np.median(plain["kappa1"]) == pytest.approx(2.0, rel=0.02)
    assert np.all(plain["kappa1"] >= plain["kappa2"])

    (scaled,) = formwork.curvature_targets(sphere, {"filters": [{"type": "scale", "kappa1": 2, "kappa2": 0.5}]})
    # Scaled per vertex, then ordered: kappa1 doubled stays the larger one.
    assert np.allclose(scaled["kappa1"], 2 * plain["kappa1"])
    assert np.allclose(scaled["kappa2"], 0.5 * plain["kappa2"])

    (clamped,) = formwork.curvature_targets(sphere, {"filters": [{"type": "clamp", "max": 1.5}]})
    assert clamped["kappa1"].max() <= 1.5 and clamped["kappa2"].max() <= 1.5
    assert np.allclose(np.minimum(plain["kappa1"], 1.5), clamped["kappa1"])


def test_region_and_layers():
    sphere = formwork.icosphere(0.5, 3)
    region = {"below_plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}
    layers = formwork.curvature_targets(sphere, {
        "filters": [{"type": "constant", "value": 0.0, "region": region}],
        "scales": [{"radius": 3, "weight": 0.5, "filters": []}]})
    assert [layer["radius"] for layer in layers] == [0, 3]
    assert layers[1]["weight"] == 0.5
    below = sphere.vertices[:, 2] < 0
    assert np.all(layers[0]["kappa1"][below] == 0)
    above = sphere.vertices[:, 2] > 0.05
    assert np.all(layers[0]["kappa1"][above] > 1.5)


def test_errors_name_the_entry():
    sphere = formwork.icosphere(0.5, 1)
    with pytest.raises(formwork.Error, match=r"filters: filters\[0\]\.type: unknown filter type 'blur'"):
        formwork.curvature_targets(sphere, {"filters": [{"type": "blur"}]})
    with pytest.raises(formwork.Error, match=r"filters: filters\[0\]: unknown key 'kappa3' \(expected one of: kappa1, kappa2"):
        formwork.curvature_targets(sphere, {"filters": [{"type": "scale", "kappa3": 2}]})
