# SPDX-License-Identifier: MIT
"""formwork.make_energy / Energy / minimize: energy blocks from the registry with checked
parameters, their energies and measured quantities on any geometry, and sums of them minimized
like deform() does."""
import math

import numpy as np
import pytest

import formwork


def equator(sphere):
    return formwork.plane_section(sphere, [0, 0, 0], [0, 0, 1])


# ---- make_energy: the declaration decides names, types and ranges


def test_make_energy_resolves_the_declared_parameters():
    energy = formwork.make_energy("energy.conformal", weight=0.5)
    declared = formwork.energy_block("energy.conformal")
    assert isinstance(energy, formwork.Energy)
    assert energy.id == "energy.conformal"
    assert energy.label == declared["label"]
    assert energy.description == declared["description"]
    # Every declared parameter, given or default.
    assert energy.parameters == {"weight": 0.5, "form": "incircle"}
    assert repr(energy) == "formwork.make_energy('energy.conformal', form='incircle', weight=0.5)"
    # help() text from the plugin's own description, with the declared parameters.
    assert declared["description"] in energy.__doc__
    assert "weight (double, default 1" in energy.__doc__


def test_an_int_is_accepted_for_a_double_parameter():
    energy = formwork.make_energy("energy.length", weight=2)
    assert energy.parameters["weight"] == 2.0 and type(energy.parameters["weight"]) is float
    assert formwork.make_energy("energy.length", weight=np.float32(0.25)).parameters["weight"] == 0.25


def test_unknown_id_lists_the_known_ids():
    with pytest.raises(formwork.Error, match=r"no energy block 'energy\.nope'.*energy\.conformal.*energy\.length"):
        formwork.make_energy("energy.nope")


def test_unknown_keyword_names_block_and_parameter():
    with pytest.raises(formwork.Error, match=r"energy\.conformal: unknown parameter 'wieght' \(known: form, weight\)"):
        formwork.make_energy("energy.conformal", wieght=1.0)


@pytest.mark.parametrize("value, given", [(True, "bool true"), ("1", "string 1")])
def test_wrong_types_are_refused(value, given):
    # bool is an int subclass in Python, but not a number for a double parameter.
    with pytest.raises(formwork.Error, match=f"energy.length: parameter 'weight' expects double, got {given}"):
        formwork.make_energy("energy.length", weight=value)
    with pytest.raises(formwork.Error, match="energy.conformal: parameter 'form' expects string, got double"):
        formwork.make_energy("energy.conformal", form=1.5)
    with pytest.raises(formwork.Error, match="energy.area: parameter 'weight': cannot use a list"):
        formwork.make_energy("energy.area", weight=[1.0])


def test_out_of_range_names_the_bound():
    with pytest.raises(formwork.Error, match=r"energy\.areal: parameter 'weight' = -1 is below the minimum 0"):
        formwork.make_energy("energy.areal", weight=-1)
    with pytest.raises(formwork.Error, match=r"energy\.areal: parameter 'weight' = nan is not a finite number"):
        formwork.make_energy("energy.areal", weight=float("nan"))


def test_values_only_the_factory_can_check_are_refused_at_creation():
    with pytest.raises(formwork.Error, match="cubic"):
        formwork.make_energy("energy.conformal", form="cubic")


# ---- evaluate and measure


@pytest.mark.parametrize("weight", [1.0, 0.3])
def test_conformal_energy_at_rest_is_its_documented_minimum(weight):
    # energy_conformal_test.cc MinimumAtTheRestShape: 2 k for the MIPS forms, 0 for the angle form.
    sphere = formwork.icosphere(1.0, 2)
    assert formwork.make_energy("energy.conformal", weight=weight).evaluate(sphere) == pytest.approx(2 * weight, rel=1e-12)
    angle = formwork.make_energy("energy.conformal", weight=weight, form="angle")
    assert angle.evaluate(sphere) == pytest.approx(0.0, abs=1e-20)
    assert angle.measure(sphere) is None


def test_conformal_energy_of_a_stretch_is_k_times_a_plus_one_over_a():
    # energy_conformal_test.cc StretchIsIndependentOfTheTessellation.
    grid = formwork.plane_grid(1.0, 1.0, 10, 10)
    stretched = grid.vertices.copy()
    a, k = 2.5, 0.8
    stretched[:, 0] *= a
    energy = formwork.make_energy("energy.conformal", weight=k)
    assert energy.evaluate(grid, positions=stretched) == pytest.approx(k * (a + 1 / a), abs=1e-12)


def test_length_measures_the_plane_section_of_a_sphere():
    r = 0.5
    sphere = formwork.icosphere(r, 4)
    path = equator(sphere)
    length = formwork.make_energy("energy.length")
    measured = length.measure(sphere, path=path)
    # The section runs along chords of the faces: a little shorter than the great circle.
    assert measured < 2 * math.pi * r
    assert measured == pytest.approx(2 * math.pi * r, rel=2e-3)
    assert measured == pytest.approx(path.length(sphere), rel=1e-14)
    # At twice the size the path is twice as long.
    assert length.measure(sphere, positions=2 * sphere.vertices, path=path) == pytest.approx(2 * measured, rel=1e-14)


def test_length_energy_is_equation_3_16():
    sphere = formwork.icosphere(1.0, 3)
    path = equator(sphere)
    k = 3.0
    energy = formwork.make_energy("energy.length", weight=k)
    rest = path.length(sphere)
    assert energy.evaluate(sphere, path=path, target=rest) == pytest.approx(0.0, abs=1e-24)
    # k / l^2 (l' - lhat)^2 with lhat = l / 2: k / 4, as a target and as a factor.
    assert energy.evaluate(sphere, path=path, target=0.5 * rest) == pytest.approx(k / 4, rel=1e-12)
    assert energy.evaluate(sphere, path=path, factor=0.5) == pytest.approx(k / 4, rel=1e-12)


def test_area_measures_a_patch():
    sphere = formwork.icosphere(1.0, 3)
    faces = formwork.select_faces_in_sphere(sphere, [0, 0, 1], 0.5)
    area = formwork.make_energy("energy.area").measure(sphere, faces=faces)
    assert area == pytest.approx(formwork.face_areas(sphere)[faces].sum(), rel=1e-12)


def test_evaluate_errors_name_the_argument():
    sphere = formwork.icosphere(1.0, 1)
    length = formwork.make_energy("energy.length")
    path = equator(sphere)
    with pytest.raises(formwork.Error, match=r"positions: 5 rows for a mesh with 42 vertices"):
        length.evaluate(sphere, positions=np.zeros((5, 3)), path=path, target=1.0)
    with pytest.raises(formwork.Error, match=r"positions: expected an array of shape \(#V, 3\), got shape \(42, 2\)"):
        length.evaluate(sphere, positions=np.zeros((42, 2)), path=path, target=1.0)
    with pytest.raises(formwork.Error, match="positions: every coordinate must be finite"):
        length.evaluate(sphere, positions=np.full((42, 3), np.nan), path=path, target=1.0)
    with pytest.raises(formwork.Error, match="path: expected a formwork.SurfacePath, got list"):
        length.evaluate(sphere, path=[0, 1, 2], target=1.0)
    with pytest.raises(formwork.Error, match="faces: face 80 is out of range, the mesh has 80"):
        formwork.make_energy("energy.area").measure(sphere, faces=[0, 80])
    with pytest.raises(formwork.Error, match="target: give target or factor, not both"):
        length.evaluate(sphere, path=path, target=1.0, factor=0.5)
    with pytest.raises(formwork.Error, match="target: expected a number, got bool"):
        length.evaluate(sphere, path=path, target=True)
    with pytest.raises(formwork.Error, match="energy.length: no path in the selection"):
        length.evaluate(sphere, target=1.0)
    with pytest.raises(formwork.Error, match="factor: energy.conformal measures no quantity"):
        formwork.make_energy("energy.conformal").evaluate(sphere, factor=0.5)
    with pytest.raises(formwork.Error, match=r"vertex_weights: expected an array of shape \(42,\)"):
        formwork.make_energy("energy.conformal").evaluate(sphere, vertex_weights=np.ones(3))
    far = formwork.SurfacePath([500, 501], [[1, 0, 0], [0, 1, 0]])
    with pytest.raises(formwork.Error, match="path: point 0 has face 500, out of range"):
        length.measure(sphere, path=far)


# ---- minimize


def test_minimize_is_deform_with_the_same_terms():
    sphere = formwork.icosphere(1.0, 3)
    setup = {
        "weights": {"conformal": 1.0, "areal": 1e-5, "position": 0.001},
        "constraints": [{"type": "length", "factor": 0.75,
                         "path": {"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}}],
        "solver": {"max_iterations": 30},
    }
    deformed, deform_report = formwork.deform(sphere, setup)
    terms = [
        formwork.make_energy("energy.conformal", weight=1.0),
        formwork.make_energy("energy.areal", weight=1e-5),
        formwork.make_energy("energy.position", weight=0.001),
        (formwork.make_energy("energy.length"), {"path": equator(sphere), "factor": 0.75}),
    ]
    minimized, report = formwork.minimize(sphere, terms, options=formwork.SolverOptions.for_deformation(max_iterations=30))
    assert report["iterations"] == deform_report["iterations"]
    assert report["final_cost"] == pytest.approx(deform_report["final_cost"], rel=1e-9)
    np.testing.assert_allclose(minimized.vertices, deformed.vertices, rtol=0, atol=1e-9)
    length = report["terms"][3]
    assert length["name"] == "terms[3] (energy.length)" and length["id"] == "energy.length"
    assert length["target"] == pytest.approx(0.75 * length["initial"], rel=1e-14)
    assert length["achieved"] == pytest.approx(deform_report["constraints"][0]["achieved"], rel=1e-9)
    assert report["terms"][0]["initial"] is None and report["terms"][0]["achieved"] is None
    # The per-term energies add up to F.
    assert sum(t["energy"] for t in report["terms"]) == pytest.approx(report["final_cost"], rel=1e-9)
    assert sum(t["initial_energy"] for t in report["terms"]) == pytest.approx(report["initial_cost"], rel=1e-12)


def test_minimize_with_a_length_factor_shortens_the_path_and_holds_fixed_vertices():
    sphere = formwork.icosphere(1.0, 3)
    path = equator(sphere)
    top = formwork.select_vertices_in_sphere(sphere, [0, 0, 1], 0.3)
    minimized, report = formwork.minimize(
        sphere,
        [formwork.make_energy("energy.conformal"), (formwork.make_energy("energy.length", weight=10.0), {"path": path, "factor": 0.5})],
        fixed=top)
    before = path.length(sphere)
    after = path.length(minimized)
    assert after == pytest.approx(0.5 * before, rel=0.02)
    assert report["terms"][1]["achieved"] == pytest.approx(after, rel=1e-12)
    assert report["final_cost"] < report["initial_cost"]
    # Fixed vertices do not move at all; the others do.
    np.testing.assert_array_equal(minimized.vertices[top], sphere.vertices[top])
    assert np.abs(minimized.vertices - sphere.vertices).max() > 0.1
    # The input mesh is untouched.
    assert np.allclose(np.linalg.norm(sphere.vertices, axis=1), 1.0)
    # A SurfacePath alone is a selection too (here without the target a length needs).
    _, one = formwork.minimize(sphere, [(formwork.make_energy("energy.path_curvature"), path)], fixed=None,
                               options=formwork.SolverOptions(max_iterations=1))
    assert one["terms"][0]["target"] is None and one["terms"][0]["initial"] is not None
    with pytest.raises(formwork.Error, match="energy.length: the target length must be positive and finite, got 0"):
        formwork.minimize(sphere, [(formwork.make_energy("energy.length"), path)])


def test_minimize_reports_progress_and_cancels():
    sphere = formwork.icosphere(1.0, 2)
    seen = []

    def progress(report):
        seen.append(report["iteration"])
        return len(seen) < 3

    # The areal term keeps the sphere from simply shrinking (one step would do then).
    terms = [formwork.make_energy("energy.conformal"), formwork.make_energy("energy.areal"),
             (formwork.make_energy("energy.length"), {"path": equator(sphere), "factor": 0.5})]
    _, report = formwork.minimize(sphere, (term for term in terms), progress=progress)
    assert report["termination"] == "cancelled"
    assert seen == [0, 1, 2]


def test_minimize_errors_name_the_term():
    sphere = formwork.icosphere(1.0, 1)
    conformal = formwork.make_energy("energy.conformal")
    length = formwork.make_energy("energy.length")
    with pytest.raises(formwork.Error, match=r"terms\[1\]: expected a formwork.Energy or an \(Energy, selection\) pair, got str"):
        formwork.minimize(sphere, [conformal, "energy.length"])
    with pytest.raises(formwork.Error, match=r"terms\[1\]: unknown selection key 'paht'"):
        formwork.minimize(sphere, [conformal, (length, {"paht": equator(sphere)})])
    with pytest.raises(formwork.Error, match=r"terms\[1\]: expected a selection dict or a formwork.SurfacePath, got int"):
        formwork.minimize(sphere, [conformal, (length, 3)])
    with pytest.raises(formwork.Error, match=r"terms\[0\]: expected \(Energy, selection\), got a tuple of 3"):
        formwork.minimize(sphere, [(length, {}, 1)])
    with pytest.raises(formwork.Error, match=r"terms\[0\]\.factor: energy.conformal measures no quantity"):
        formwork.minimize(sphere, [(conformal, {"factor": 2.0})])
    with pytest.raises(formwork.Error, match="fixed: vertex 42 is out of range"):
        formwork.minimize(sphere, [conformal], fixed=[0, 42])
    with pytest.raises(formwork.Error, match=r"fixed: expected a one-dimensional array of indices, got shape \(1, 2\)"):
        formwork.minimize(sphere, [conformal], fixed=[[0, 1]])
    with pytest.raises(formwork.Error, match="fixed: expected integer indices, got dtype float64"):
        formwork.minimize(sphere, [conformal], fixed=np.array([0.5]))
    with pytest.raises(formwork.Error, match="options: expected a formwork.SolverOptions or None, got dict"):
        formwork.minimize(sphere, [conformal], options={"max_iterations": 3})
    with pytest.raises(formwork.Error, match="terms: no energy terms"):
        formwork.minimize(sphere, [])
