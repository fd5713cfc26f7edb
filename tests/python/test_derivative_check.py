# SPDX-License-Identifier: MIT
"""formwork.check_derivatives: the shipped derivative checker (formwork/derivative_check.h).

Every shipped energy block passes with a selection it needs; the test-only block
test.scaled_jacobian (its Jacobian multiplied by 1.1) fails with the block and the worst entry
named, and passes with jacobian_scale=1.
"""
import os

import numpy as np
import pytest

import formwork


@pytest.fixture(scope="module")
def sphere():
    return formwork.icosphere(radius=1.0, subdivisions=2)


@pytest.fixture(scope="module")
def scaled_jacobian_energy():
    folder = os.environ.get("FORMWORK_TEST_FAKE_ENERGY_DIR")
    if not folder:
        pytest.skip("FORMWORK_TEST_FAKE_ENERGY_DIR is not set (run through ctest)")
    formwork.load_plugins(folder)
    return formwork.make_energy("test.scaled_jacobian")


def selection_for(block_id, sphere):
    path = formwork.plane_section(sphere, point=[0, 0, 0.1], normal=[0, 0.2, 1])
    faces = list(range(40))
    return {
        "energy.area": {"faces": faces, "factor": 1.2},
        "energy.length": {"path": path, "factor": 0.8},
        "energy.normal_curvature": {"path": path, "target": 0.5},
        "energy.path_curvature": {"path": path, "target": 0.0},
        "energy.position": {"vertices": [0, 3, 5]},
        "energy.triangle_metric": {"faces": faces,
                                   "element_targets": np.tile([1.0, 1.0, np.pi - 2.0, 0.05], len(faces))},
    }.get(block_id, {})


SHIPPED = ["energy.area", "energy.areal", "energy.conformal", "energy.curvature", "energy.length",
           "energy.normal_curvature", "energy.path_curvature", "energy.position",
           "energy.triangle_metric"]


def test_every_shipped_energy_block_is_listed():
    ids = {b["id"] for b in formwork.energy_blocks()}
    assert set(SHIPPED) <= ids


@pytest.mark.parametrize("block_id", SHIPPED)
def test_every_shipped_energy_block_passes(block_id, sphere):
    report = formwork.check_derivatives(formwork.make_energy(block_id), sphere,
                                        **selection_for(block_id, sphere))
    assert report.passed, report.summary
    assert bool(report)
    assert report.energy == block_id
    assert report.num_configurations == 3
    assert report.num_checked == 3 * report.num_residual_blocks > 0
    assert report.max_relative_error < 1e-6
    assert str(report).startswith(block_id + ": passed")


@pytest.mark.parametrize("form", ["cotangent", "angle"])
def test_other_conformal_forms_pass(form, sphere):
    report = formwork.check_derivatives(formwork.make_energy("energy.conformal", form=form), sphere)
    assert report.passed, report.summary


def test_a_jacobian_scaled_by_1_1_fails_naming_the_block(scaled_jacobian_energy, sphere):
    report = formwork.check_derivatives(scaled_jacobian_energy, sphere)
    assert not report.passed
    assert not report
    assert report.summary.startswith("test.scaled_jacobian: FAILED")
    assert "residual block" in report.summary and "vertex" in report.summary
    assert report.num_failed == report.num_checked
    assert report.max_relative_error == pytest.approx(0.1 / 1.1, rel=1e-5)
    worst = report.failures[0]
    assert worst["evaluated"] and not worst["passed"]
    assert 0 <= worst["worst_vertex"] < sphere.num_vertices
    assert worst["worst_analytic"] == pytest.approx(1.1 * worst["worst_finite_difference"], rel=1e-6)
    assert len(report.blocks) == report.num_checked


def test_the_same_block_with_a_correct_jacobian_passes(scaled_jacobian_energy, sphere):
    correct = formwork.make_energy("test.scaled_jacobian", jacobian_scale=1.0)
    assert formwork.check_derivatives(correct, sphere).passed
    # A loose tolerance lets the wrong one through: the check is against `tolerance`.
    assert formwork.check_derivatives(scaled_jacobian_energy, sphere, tolerance=0.1).passed


def test_options_and_a_given_configuration(sphere):
    areal = formwork.make_energy("energy.areal")
    report = formwork.check_derivatives(areal, sphere, configurations=5, seed=4, displacement=0.2)
    assert report.num_configurations == 5 and report.passed
    assert report.scale == pytest.approx(np.mean(formwork.edge_lengths(sphere)), rel=1e-14)
    stretched = sphere.vertices * np.array([1.3, 1.0, 0.8])
    one = formwork.check_derivatives(areal, sphere, positions=stretched)
    assert one.num_configurations == 1 and one.passed, one.summary
    with pytest.raises(formwork.Error, match="num_configurations must be at least 1"):
        formwork.check_derivatives(areal, sphere, configurations=0)
    with pytest.raises(formwork.Error, match="positions"):
        formwork.check_derivatives(areal, sphere, positions=np.zeros((3, 3)))
    with pytest.raises(formwork.Error, match="no path in the selection"):
        formwork.check_derivatives(formwork.make_energy("energy.length"), sphere, target=1.0)
