# SPDX-License-Identifier: MIT
"""formwork.Mesh: numpy round trips, validation through formwork.Error, attributes, copies."""
import copy
import pickle

import numpy as np
import pytest

import formwork
from formwork import _formwork

# A tetrahedron with outward (counter-clockwise seen from outside) faces.
TET_VERTICES = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
TET_FACES = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int32)


@pytest.fixture
def tet():
    return formwork.Mesh(TET_VERTICES, TET_FACES)


def test_round_trip_numpy_mesh_numpy(tet):
    vertices, faces = tet.vertices, tet.faces
    assert vertices.shape == (4, 3) and vertices.dtype == np.float64
    assert faces.shape == (4, 3) and faces.dtype == np.int32
    np.testing.assert_array_equal(vertices, TET_VERTICES)
    np.testing.assert_array_equal(faces, TET_FACES)
    assert (tet.num_vertices, tet.num_faces, tet.num_edges) == (4, 4, 6)


def test_round_trip_of_a_larger_mesh_is_exact():
    sphere = formwork.icosphere(1.0, 3)
    rebuilt = formwork.Mesh(sphere.vertices, sphere.faces)
    np.testing.assert_array_equal(rebuilt.vertices, sphere.vertices)
    np.testing.assert_array_equal(rebuilt.faces, sphere.faces)
    assert rebuilt.num_edges == sphere.num_edges


def test_accepts_lists_int64_and_non_contiguous_arrays():
    mesh = formwork.Mesh(TET_VERTICES.tolist(), TET_FACES.tolist())
    assert mesh.num_faces == 4
    mesh = formwork.Mesh(np.asfortranarray(TET_VERTICES), TET_FACES.astype(np.int64))
    np.testing.assert_array_equal(mesh.vertices, TET_VERTICES)
    wide = np.zeros((4, 6))
    wide[:, ::2] = TET_VERTICES
    mesh = formwork.Mesh(wide[:, ::2], TET_FACES)
    np.testing.assert_array_equal(mesh.vertices, TET_VERTICES)


def test_returned_arrays_are_copies(tet):
    vertices = tet.vertices
    vertices[0] = [5.0, 5.0, 5.0]
    np.testing.assert_array_equal(tet.vertices[0], [0.0, 0.0, 0.0])


def test_set_vertices(tet):
    tet.vertices = 2.0 * TET_VERTICES
    np.testing.assert_array_equal(tet.vertices, 2.0 * TET_VERTICES)
    np.testing.assert_array_equal(tet.faces, TET_FACES)


def test_set_vertices_with_wrong_row_count_raises(tet):
    with pytest.raises(formwork.Error, match="4 rows"):
        tet.vertices = TET_VERTICES[:3]
    np.testing.assert_array_equal(tet.vertices, TET_VERTICES)


def test_set_vertices_non_finite_raises(tet):
    bad = TET_VERTICES.copy()
    bad[1, 1] = np.inf
    with pytest.raises(formwork.Error):
        tet.vertices = bad


@pytest.mark.parametrize("vertices,faces,fragment", [
    (np.zeros((4, 2)), TET_FACES, r"vertices.*\(#V, 3\).*\(4, 2\)"),
    (TET_VERTICES, TET_FACES[:, :2], r"faces.*\(#F, 3\).*\(4, 2\)"),
    (TET_VERTICES, TET_FACES.astype(np.float64), "integer"),
    (TET_VERTICES, np.array([[0, 1, 2**40]]), "out of range"),
    ("not an array", TET_FACES, "vertices"),
])
def test_bad_arrays_raise_error_naming_the_argument(vertices, faces, fragment):
    with pytest.raises(formwork.Error, match=fragment):
        formwork.Mesh(vertices, faces)


def test_face_index_out_of_range_raises(tet):
    with pytest.raises(formwork.Error, match="4"):
        formwork.Mesh(TET_VERTICES, np.array([[0, 1, 4]]))
    with pytest.raises(formwork.Error):
        formwork.Mesh(TET_VERTICES, np.array([[0, 1, -1]]))


def test_face_repeating_a_vertex_raises():
    with pytest.raises(formwork.Error):
        formwork.Mesh(TET_VERTICES, np.array([[0, 1, 1]]))


def test_non_finite_coordinate_raises():
    vertices = TET_VERTICES.copy()
    vertices[2, 0] = np.nan
    with pytest.raises(formwork.Error):
        formwork.Mesh(vertices, TET_FACES)


def test_error_type_and_parts():
    assert issubclass(formwork.Error, ValueError)
    assert formwork.Error.__module__ == "formwork"
    with pytest.raises(formwork.Error) as info:
        formwork.Mesh(np.zeros((4, 2)), TET_FACES)
    error = info.value
    assert error.where == "vertices"
    assert error.problem
    assert str(error) == f"{error.where}: {error.problem}"


def test_empty_mesh():
    mesh = formwork.Mesh()
    assert (mesh.num_vertices, mesh.num_faces, mesh.num_edges) == (0, 0, 0)
    assert mesh.vertices.shape == (0, 3)
    assert mesh.faces.shape == (0, 3)
    assert formwork.genus(mesh) == -1
    empty = formwork.Mesh(np.zeros((0, 3)), np.zeros((0, 3)))
    assert empty.num_vertices == 0


def test_isolated_vertices_are_kept():
    vertices = np.vstack([TET_VERTICES, [[9.0, 9.0, 9.0]]])
    mesh = formwork.Mesh(vertices, TET_FACES)
    assert mesh.num_vertices == 5
    assert formwork.find_mesh_defects(mesh)["isolated_vertices"] == [4]


def test_vertex_and_face_attributes(tet):
    assert tet.vertex_attribute_names() == [] and tet.face_attribute_names() == []
    tet.set_vertex_attribute("weight", [1, 2, 3, 4])
    tet.set_vertex_attribute("kappa1", np.arange(4.0) / 2)
    tet.set_face_attribute("segment", np.array([0, 0, 1, 1], dtype=np.int32))
    assert tet.vertex_attribute_names() == ["kappa1", "weight"]
    assert tet.face_attribute_names() == ["segment"]
    assert tet.has_vertex_attribute("weight") and not tet.has_vertex_attribute("segment")
    assert tet.has_face_attribute("segment")
    weight = tet.vertex_attribute("weight")
    assert weight.dtype == np.float64 and weight.shape == (4,)
    np.testing.assert_array_equal(weight, [1.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(tet.face_attribute("segment"), [0.0, 0.0, 1.0, 1.0])
    tet.set_vertex_attribute("weight", np.zeros(4))
    np.testing.assert_array_equal(tet.vertex_attribute("weight"), np.zeros(4))
    tet.remove_vertex_attribute("weight")
    assert tet.vertex_attribute_names() == ["kappa1"]
    tet.remove_face_attribute("segment")
    assert not tet.has_face_attribute("segment")


def test_attribute_with_wrong_length_raises(tet):
    with pytest.raises(formwork.Error, match=r"weight.*\(4,\).*\(3,\)"):
        tet.set_vertex_attribute("weight", [1.0, 2.0, 3.0])
    with pytest.raises(formwork.Error, match="segment"):
        tet.set_face_attribute("segment", np.zeros((4, 1)))
    assert not tet.has_vertex_attribute("weight")


def test_missing_attribute_raises(tet):
    with pytest.raises(formwork.Error, match="nope"):
        tet.vertex_attribute("nope")
    with pytest.raises(formwork.Error, match="nope"):
        tet.face_attribute("nope")


def test_copies_are_deep(tet):
    tet.set_vertex_attribute("weight", np.ones(4))
    for other in (tet.copy(), copy.copy(tet), copy.deepcopy(tet)):
        other.vertices = TET_VERTICES + 1.0
        other.set_vertex_attribute("weight", np.zeros(4))
        np.testing.assert_array_equal(tet.vertices, TET_VERTICES)
        np.testing.assert_array_equal(tet.vertex_attribute("weight"), np.ones(4))
        np.testing.assert_array_equal(other.faces, TET_FACES)


def test_pickle_round_trip(tet):
    tet.set_vertex_attribute("weight", np.arange(4.0))
    tet.set_face_attribute("area", formwork.face_areas(tet))
    other = pickle.loads(pickle.dumps(tet))
    np.testing.assert_array_equal(other.vertices, TET_VERTICES)
    np.testing.assert_array_equal(other.faces, TET_FACES)
    np.testing.assert_array_equal(other.vertex_attribute("weight"), np.arange(4.0))
    np.testing.assert_array_equal(other.face_attribute("area"), formwork.face_areas(tet))


def test_repr(tet):
    assert repr(tet) == "formwork.Mesh(num_vertices=4, num_faces=4, num_edges=6)"
    tet.set_vertex_attribute("weight", np.ones(4))
    assert repr(tet).endswith("attributes=1)")


def test_package_exports_every_public_name_with_a_docstring():
    public = {name for name in dir(_formwork) if not name.startswith("_")}
    assert public == set(formwork.__all__)
    for name in formwork.__all__:
        item = getattr(formwork, name)
        assert item is getattr(_formwork, name)
        assert item.__doc__ and len(item.__doc__.strip()) > 20, name
    for name in dir(formwork.Mesh):
        if not name.startswith("_"):
            assert getattr(formwork.Mesh, name).__doc__, f"Mesh.{name}"
    assert formwork.Mesh.__module__ == "formwork"
    assert formwork.__version__.count(".") == 2


def test_vertices_view_is_a_live_read_only_view_without_a_copy():
    mesh = formwork.icosphere(1.0, 2)
    view = mesh.vertices_view
    assert view.shape == (mesh.num_vertices, 3) and view.dtype == np.float64
    assert not view.flags.writeable
    # Two views are the same memory (the mesh's own), a copy is not.
    assert np.shares_memory(view, mesh.vertices_view)
    assert not np.shares_memory(view, mesh.vertices)
    assert np.array_equal(view, mesh.vertices)
    mesh.vertices = 2.0 * mesh.vertices
    assert np.array_equal(view, mesh.vertices)  # follows the mesh
    with pytest.raises(ValueError, match="read-only"):
        view[0, 0] = 1.0
    expected = mesh.vertices
    del mesh  # the view keeps the mesh alive
    assert np.array_equal(view, expected)
    assert formwork.Mesh().vertices_view.shape == (0, 3)
