# SPDX-License-Identifier: MIT
"""Mesh files: real meshes, write/read round trips per format, and errors that name the file."""
import math
import pathlib
import re

import numpy as np
import pytest

import formwork


def write_text(path, text):
    path.write_text(text)
    return path


def nearest_distances(points, reference):
    """Distance from each row of `points` to the nearest row of `reference`."""
    return np.min(np.linalg.norm(points[:, None, :] - reference[None, :, :], axis=2), axis=1)


def test_read_fandisk(mesh_dir):
    fandisk = formwork.read_mesh(mesh_dir / "fandisk.off")
    assert fandisk.num_vertices == 6475
    assert formwork.genus(fandisk) == 0
    assert formwork.boundary_loops(fandisk) == []
    assert formwork.connected_components(fandisk) == 1
    # Closed surface: every edge has two faces.
    assert 2 * fandisk.num_edges == 3 * fandisk.num_faces
    assert formwork.surface_area(fandisk) > 0


def test_read_bunny(mesh_dir):
    bunny = formwork.read_mesh(str(mesh_dir / "bunny00.off"))
    assert bunny.num_vertices == 37706
    areas = formwork.barycentric_vertex_areas(bunny)
    assert math.isclose(areas.sum(), formwork.surface_area(bunny), rel_tol=1e-9)


def test_inspect_fandisk(mesh_dir):
    info = formwork.inspect(mesh_dir / "fandisk.off")
    assert isinstance(info, dict)
    assert info["vertices"] == 6475
    assert info["genus"] == 0
    assert info["boundary_loops"] == 0
    assert info["connected_components"] == 1
    fandisk = formwork.read_mesh(mesh_dir / "fandisk.off")
    assert info["faces"] == fandisk.num_faces and info["edges"] == fandisk.num_edges
    assert math.isclose(info["surface_area"], formwork.surface_area(fandisk), rel_tol=1e-9)
    assert "fandisk.off" in info["path"]
    low, high = formwork.bounding_box(fandisk)
    assert info["bounding_box"] == {"min": low.tolist(), "max": high.tolist()}
    assert info["defects"] == []
    for key in ("zero_area_faces", "duplicate_faces", "non_manifold_edges", "isolated_vertices"):
        assert info[key] == 0, key


def test_inspect_is_what_the_cli_prints(mesh_dir, cli_json):
    for name in ("fandisk.off", "bunny00.off"):
        assert formwork.inspect(mesh_dir / name) == cli_json("info", mesh_dir / name)


@pytest.mark.parametrize("extension,binary", [
    ("off", False), ("obj", False), ("ply", False), ("ply", True), ("stl", False), ("stl", True),
])
def test_write_read_round_trip(tmp_path, extension, binary):
    torus = formwork.torus(2.0, 0.5, 24, 12)
    path = tmp_path / f"torus.{extension}"
    formwork.write_mesh(torus, path, binary=binary)
    assert path.is_file()
    back = formwork.read_mesh(path)
    assert (back.num_vertices, back.num_faces, back.num_edges) == (
        torus.num_vertices, torus.num_faces, torus.num_edges)
    assert formwork.genus(back) == 1
    if extension == "stl":
        # STL stores a triangle soup (in float32): vertices are merged back by position, so
        # their order may change; compare the point sets and the total area.
        assert np.max(nearest_distances(back.vertices, torus.vertices)) < 1e-6
        assert np.max(nearest_distances(torus.vertices, back.vertices)) < 1e-6
        assert math.isclose(formwork.surface_area(back), formwork.surface_area(torus),
                            rel_tol=1e-6)
        np.testing.assert_allclose(formwork.face_normals(back).sum(axis=0), 0.0, atol=1e-4)
    else:
        np.testing.assert_allclose(back.vertices, torus.vertices, rtol=0, atol=1e-6)
        np.testing.assert_array_equal(back.faces, torus.faces)


@pytest.mark.parametrize("name,binary", [
    ("sphere.off", False), ("sphere.obj", False), ("sphere.ply", False), ("sphere.ply", True),
])
def test_round_trip_keeps_double_precision(tmp_path, name, binary):
    sphere = formwork.icosphere(1.0, 2)
    formwork.write_mesh(sphere, tmp_path / name, binary=binary)
    back = formwork.read_mesh(tmp_path / name)
    # OFF, OBJ and PLY store every coordinate exactly (mesh_io.h); STL alone is float32.
    np.testing.assert_array_equal(back.vertices, sphere.vertices, err_msg=name)


def test_write_refuses_to_overwrite(tmp_path):
    path = tmp_path / "grid.off"
    formwork.write_mesh(formwork.plane_grid(1.0, 1.0, 2, 2), path)
    before = path.read_bytes()
    with pytest.raises(formwork.Error, match="grid.off"):
        formwork.write_mesh(formwork.icosphere(1.0, 1), path)
    assert path.read_bytes() == before
    formwork.write_mesh(formwork.icosphere(1.0, 1), path, overwrite=True)
    assert formwork.read_mesh(path).num_vertices == 42
    # No temporary files left next to the target.
    assert [p.name for p in tmp_path.iterdir()] == ["grid.off"]


def test_write_to_missing_folder_raises(tmp_path):
    with pytest.raises(formwork.Error):
        formwork.write_mesh(formwork.icosphere(1.0, 0), tmp_path / "missing" / "a.off")


def test_unknown_extension_raises(tmp_path):
    with pytest.raises(formwork.Error, match=r"mesh\.xyz"):
        formwork.write_mesh(formwork.icosphere(1.0, 0), tmp_path / "mesh.xyz")
    write_text(tmp_path / "mesh.xyz", "OFF\n0 0 0\n")
    with pytest.raises(formwork.Error, match=r"mesh\.xyz"):
        formwork.read_mesh(tmp_path / "mesh.xyz")


def test_face_index_out_of_range_names_file_and_line(tmp_path):
    path = write_text(tmp_path / "bad.off",
                      "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
    with pytest.raises(formwork.Error) as info:
        formwork.read_mesh(path)
    message = str(info.value)
    assert "bad.off" in message
    assert re.search(r"bad\.off:6\b", message), message
    assert "7" in info.value.problem
    assert info.value.where.endswith("bad.off:6")
    with pytest.raises(formwork.Error, match="bad.off"):
        formwork.read_raw_mesh(path)
    with pytest.raises(formwork.Error, match="bad.off"):
        formwork.inspect(path)


def test_missing_file_raises(tmp_path):
    with pytest.raises(formwork.Error, match="nothing.off"):
        formwork.read_mesh(tmp_path / "nothing.off")


@pytest.mark.parametrize("name,text", [
    ("empty.off", ""),
    ("truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n"),
    ("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"),
    ("bad_index.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n"),
])
def test_broken_files_raise_naming_the_file(tmp_path, name, text):
    path = write_text(tmp_path / name, text)
    with pytest.raises(formwork.Error, match=re.escape(name)):
        formwork.read_mesh(path)


def test_refuse_defects(tmp_path):
    # Two triangles and a vertex no face uses.
    path = write_text(tmp_path / "isolated.off",
                      "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n7 7 7\n3 0 1 2\n3 0 2 3\n")
    with pytest.raises(formwork.Error, match="isolated.off"):
        formwork.read_mesh(path)
    mesh = formwork.read_mesh(path, refuse_defects=False)
    assert (mesh.num_vertices, mesh.num_faces) == (5, 2)
    assert math.isclose(formwork.surface_area(mesh), 1.0)
    info = formwork.inspect(path)
    assert info["isolated_vertices"] == 1 and info["vertices"] == 5
    assert any("isolated.off" in line for line in info["defects"])


def test_duplicate_face_is_dropped_when_defects_are_allowed(tmp_path):
    path = write_text(tmp_path / "duplicate.off",
                      "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n")
    with pytest.raises(formwork.Error, match="duplicate.off"):
        formwork.read_mesh(path)
    assert formwork.read_mesh(path, refuse_defects=False).num_faces == 1
    raw = formwork.read_raw_mesh(path)
    assert raw["faces"].shape == (2, 3)
    defects = formwork.find_mesh_defects(raw["vertices"], raw["faces"])
    assert defects["duplicate_faces"] == [1] and defects["any"]


def test_read_raw_mesh_reports_source_lines(tmp_path):
    path = write_text(tmp_path / "quad.obj",
                      "# a quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\nf 1 2 3 4\n")
    raw = formwork.read_raw_mesh(path)
    assert raw["path"].endswith("quad.obj")
    assert raw["vertices"].shape == (4, 3) and raw["vertices"].dtype == np.float64
    # The quad is fan-triangulated into two triangles from its first vertex.
    np.testing.assert_array_equal(raw["faces"], [[0, 1, 2], [0, 2, 3]])
    assert raw["faces"].dtype == np.int32
    assert raw["vertex_lines"] == [2, 3, 4, 5]
    assert raw["face_lines"] == [7, 7]


def test_find_mesh_defects():
    clean = formwork.find_mesh_defects(formwork.icosphere(1.0, 1))
    assert clean == {"zero_area_faces": [], "duplicate_faces": [], "non_manifold_faces": [],
                     "non_manifold_edges": 0, "isolated_vertices": [], "any": False}
    # Three triangles on one edge (0, 1), and a zero-area sliver.
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1],
                         [2, 0, 0], [3, 0, 0], [4, 0, 0]], dtype=float)
    faces = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [5, 6, 7]])
    defects = formwork.find_mesh_defects(vertices, faces)
    assert defects["non_manifold_edges"] >= 1
    assert defects["non_manifold_faces"] == [2]
    assert defects["zero_area_faces"] == [3]
    assert defects["any"]
    with pytest.raises(formwork.Error, match="out of range|vertices"):
        formwork.find_mesh_defects(vertices, np.array([[0, 1, 8]]))


def test_paths_may_be_str_or_pathlike(tmp_path):
    sphere = formwork.icosphere(1.0, 1)
    formwork.write_mesh(sphere, str(tmp_path / "a.ply"), binary=True)
    formwork.write_mesh(sphere, pathlib.PurePath(tmp_path / "b.ply"))
    assert formwork.read_mesh(str(tmp_path / "a.ply")).num_vertices == 42
    assert formwork.read_mesh(tmp_path / "b.ply").num_vertices == 42


def test_ply_writes_attributes_only_when_asked(tmp_path):
    sphere = formwork.icosphere(1.0, 1)
    sphere.set_vertex_attribute("weight", np.arange(42.0))
    sphere.set_face_attribute("segment", np.zeros(80))
    formwork.write_mesh(sphere, tmp_path / "with.ply")
    formwork.write_mesh(sphere, tmp_path / "without.ply", write_attributes=False)
    header = (tmp_path / "with.ply").read_text().split("end_header")[0]
    assert re.search(r"element vertex 42\n(property .*\n)*property \w+ weight\n", header), header
    assert re.search(r"element face 80\n(property .*\n)*property \w+ segment\n", header), header
    plain = (tmp_path / "without.ply").read_text().split("end_header")[0]
    assert "weight" not in plain and "segment" not in plain
    for name in ("with.ply", "without.ply"):
        back = formwork.read_mesh(tmp_path / name)
        np.testing.assert_array_equal(back.faces, sphere.faces)
