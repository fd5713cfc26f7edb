# SPDX-License-Identifier: MIT
"""Selectors and surface paths from Python: vertex sets and face patches against numpy, paths
with their points and lengths, and errors that name the selector or argument."""
import math

import numpy as np
import pytest

import formwork


@pytest.fixture(scope="module")
def sphere():
    return formwork.icosphere(1.0, 3)


# ---- vertex sets and face patches, checked against numpy


def test_vertices_in_sphere_match_numpy(sphere):
    center, radius = np.array([0.3, -0.2, 0.9]), 0.6
    selected = formwork.select_vertices_in_sphere(sphere, center, radius)
    expected = np.flatnonzero(np.linalg.norm(sphere.vertices - center, axis=1) <= radius)
    assert selected.dtype == np.int32
    np.testing.assert_array_equal(selected, expected)
    assert 0 < len(selected) < sphere.num_vertices


def test_vertices_in_box_and_below_plane_match_numpy(sphere):
    lo, hi = np.array([-0.5, -0.5, 0.2]), np.array([0.5, 0.7, 1.0])
    inside = np.all((sphere.vertices >= lo) & (sphere.vertices <= hi), axis=1)
    np.testing.assert_array_equal(formwork.select_vertices_in_box(sphere, lo, hi), np.flatnonzero(inside))
    point, normal = np.array([0, 0, 0.1]), np.array([0.2, 0.0, 2.0])
    below = (sphere.vertices - point) @ normal < 0
    np.testing.assert_array_equal(formwork.select_vertices_below_plane(sphere, point, normal), np.flatnonzero(below))


def test_faces_in_sphere_and_box_match_numpy(sphere):
    faces = sphere.faces
    center, radius = [0, 0, -1], 0.7
    near = np.linalg.norm(sphere.vertices - center, axis=1) <= radius
    np.testing.assert_array_equal(formwork.select_faces_in_sphere(sphere, center, radius),
                                  np.flatnonzero(near[faces].all(axis=1)))
    lo, hi = [-1, -1, 0.5], [1, 1, 1]
    inside = np.all((sphere.vertices >= lo) & (sphere.vertices <= hi), axis=1)
    np.testing.assert_array_equal(formwork.select_faces_in_box(sphere, lo, hi), np.flatnonzero(inside[faces].all(axis=1)))


def test_explicit_lists_are_checked_sorted_and_deduplicated(sphere):
    np.testing.assert_array_equal(formwork.select_vertices(sphere, [9, 3, 9, 0]), [0, 3, 9])
    np.testing.assert_array_equal(formwork.select_faces(sphere, np.array([7, 2], dtype=np.int64)), [2, 7])
    with pytest.raises(formwork.Error, match="selector vertices: vertex 642 out of range, the mesh has 642 vertices"):
        formwork.select_vertices(sphere, [1, 642])
    with pytest.raises(formwork.Error, match="selector faces: the list of faces is empty"):
        formwork.select_faces(sphere, [])
    with pytest.raises(formwork.Error, match="vertices: expected integer indices, got dtype float64"):
        formwork.select_vertices(sphere, [1.5])


def test_selector_errors_name_the_selector_and_argument(sphere):
    with pytest.raises(formwork.Error, match="selector sphere: no vertex within 0.1 of"):
        formwork.select_vertices_in_sphere(sphere, [5, 5, 5], 0.1)
    with pytest.raises(formwork.Error, match="selector sphere: need a finite center and a positive finite radius"):
        formwork.select_vertices_in_sphere(sphere, [0, 0, 1], -1.0)
    with pytest.raises(formwork.Error, match="selector face sphere: no face with all its vertices within"):
        formwork.select_faces_in_sphere(sphere, [5, 5, 5], 0.1)
    with pytest.raises(formwork.Error, match="selector below_plane: no vertex below the plane"):
        formwork.select_vertices_below_plane(sphere, [0, 0, -2], [0, 0, 1])
    with pytest.raises(formwork.Error, match=r"center: expected an array of shape \(3,\), got shape \(2,\)"):
        formwork.select_faces_in_sphere(sphere, [0, 0], 1.0)
    with pytest.raises(formwork.Error, match="selector box: min .* exceeds max"):
        formwork.select_vertices_in_box(sphere, [1, 1, 1], [0, 0, 0])
    with pytest.raises(formwork.Error, match=r"normal: expected an array of shape \(3,\)"):
        formwork.plane_section(sphere, [0, 0, 0], [0, 1])


# ---- surface paths


def test_plane_section_of_a_cylinder_is_the_inscribed_polygon():
    # plane_section_test.cc: between two rings the plane crosses the n vertical edges and the n
    # diagonals, and the loop is exactly the regular n-gon inscribed in the circle.
    n, r = 16, 1.0
    cylinder = formwork.cylinder(r, 2.0, 4, n)
    loop = formwork.plane_section(cylinder, [0, 0, 0.7], [0, 0, 1])
    assert isinstance(loop, formwork.SurfacePath)
    assert loop.closed and loop.num_points == 2 * n == len(loop) and loop.num_segments == 2 * n
    assert loop.length(cylinder) == pytest.approx(n * 2 * r * math.sin(math.pi / n), rel=1e-12)
    points = loop.points(cylinder)
    assert points.shape == (2 * n, 3)
    np.testing.assert_allclose(points[:, 2], 0.7, atol=1e-12)
    # On the circle (vertical edges) or on the chords between (diagonals).
    radii = np.linalg.norm(points[:, :2], axis=1)
    assert (radii <= r + 1e-12).all() and (radii >= r * math.cos(math.pi / n) - 1e-12).all()
    assert np.isclose(radii, r, atol=1e-12).sum() == n
    # Points lie on edges: one barycentric coordinate is zero.
    assert (np.min(loop.barycentric, axis=1) == 0).all()
    assert loop.faces.dtype == np.int32 and loop.faces.shape == (2 * n,)


def test_plane_section_of_a_sphere_is_close_to_the_great_circle(sphere):
    loop = formwork.plane_section(sphere, [0, 0, 0], [0, 0, 1])
    assert loop.closed
    assert loop.length(sphere) == pytest.approx(2 * math.pi, rel=0.01)
    # On scaled positions the length scales.
    assert loop.length(sphere, positions=3 * sphere.vertices) == pytest.approx(3 * loop.length(sphere), rel=1e-14)


def test_shortest_surface_path_runs_along_edges_between_the_vertices(sphere):
    a = int(np.argmax(sphere.vertices[:, 2]))
    b = int(np.argmin(sphere.vertices[:, 2]))
    path = formwork.shortest_surface_path(sphere, [a, b])
    assert not path.closed
    points = path.points(sphere)
    np.testing.assert_allclose(points[0], sphere.vertices[a], atol=1e-15)
    np.testing.assert_allclose(points[-1], sphere.vertices[b], atol=1e-15)
    # Every point is a vertex: a coordinate of one.
    assert (np.max(path.barycentric, axis=1) == 1).all()
    # Pole to pole: at least the chord, at most a little more than the half great circle.
    assert 2.0 < path.length(sphere) < 1.1 * math.pi
    closed = formwork.shortest_surface_path(sphere, [a, b], closed=True)
    assert closed.closed and closed.num_segments == closed.num_points


def test_faces_inside_a_path_cut_a_grid_along_a_column():
    grid = formwork.plane_grid(1.0, 1.0, 10, 10)
    v = grid.vertices
    bottom = int(np.flatnonzero(np.isclose(v[:, 0], 0.5) & np.isclose(v[:, 1], 0.0))[0])
    top = int(np.flatnonzero(np.isclose(v[:, 0], 0.5) & np.isclose(v[:, 1], 1.0))[0])
    cut = formwork.shortest_surface_path(grid, [bottom, top])
    assert cut.num_points == 11
    centroids = v[grid.faces].mean(axis=1)
    left = np.flatnonzero(centroids[:, 0] < 0.5)
    seed = int(left[len(left) // 2])
    np.testing.assert_array_equal(formwork.select_faces_inside_path(grid, cut, seed), left)
    with pytest.raises(formwork.Error, match="selector inside_path: seed face 200 out of range"):
        formwork.select_faces_inside_path(grid, cut, 200)
    section = formwork.plane_section(grid, [0.55, 0.5, 0], [1, 0, 0])
    with pytest.raises(formwork.Error, match="is not at a vertex"):
        formwork.select_faces_inside_path(grid, section, seed)


def test_surface_path_from_arrays_and_its_errors(sphere):
    a, b = formwork.mesh_point_at_vertex(sphere, 0), formwork.mesh_point_at_vertex(sphere, 5)
    assert np.array_equal(np.sort(a[1]), [0, 0, 1])
    path = formwork.SurfacePath([a[0], b[0]], [a[1], b[1]])
    assert path.length(sphere) == pytest.approx(np.linalg.norm(sphere.vertices[0] - sphere.vertices[5]), rel=1e-14)
    assert repr(path) == "formwork.SurfacePath(2 points, open)"
    with pytest.raises(formwork.Error, match=r"barycentric: point 1: \(0.5, 0.2, 0.2\) must be non-negative and sum to 1"):
        formwork.SurfacePath([0, 1], [[1, 0, 0], [0.5, 0.2, 0.2]])
    with pytest.raises(formwork.Error, match=r"barycentric: point 0: \(-0.5, 1.5, 0\)"):
        formwork.SurfacePath([0], [[-0.5, 1.5, 0]])
    with pytest.raises(formwork.Error, match="barycentric: 1 rows for 2 faces"):
        formwork.SurfacePath([0, 1], [[1, 0, 0]])
    with pytest.raises(formwork.Error, match="faces: point 0: face -3 is negative"):
        formwork.SurfacePath([-3], [[1, 0, 0]])
    far = formwork.SurfacePath([0, 5000], [[1, 0, 0], [1, 0, 0]])
    with pytest.raises(formwork.Error, match="face 5000 out of range, the mesh has 1280 faces"):
        far.length(sphere)
    with pytest.raises(formwork.Error, match="positions: 3 rows for a mesh with 642 vertices"):
        path.length(sphere, positions=np.zeros((3, 3)))
    with pytest.raises(formwork.Error, match="vertex 642 out of range"):
        formwork.mesh_point_at_vertex(sphere, 642)


def test_paths_and_patches_feed_the_energies(sphere):
    # A path from a selector measured by energy.length equals its own length; a patch from a
    # selector measured by energy.area equals its faces' areas.
    # faces_inside_path_test.cc BothSidesOfAnEquatorLoop: a loop through four vertices near the
    # equator splits the sphere into two patches.
    picks = [int(np.argmin(np.linalg.norm(sphere.vertices - d, axis=1)))
             for d in ([1, 0, 0.05], [0, 1, -0.05], [-1, 0, 0.05], [0, -1, -0.05])]
    path = formwork.shortest_surface_path(sphere, picks, closed=True)
    assert formwork.make_energy("energy.length").measure(sphere, path=path) == pytest.approx(path.length(sphere), rel=1e-14)
    north = formwork.mesh_point_at_vertex(sphere, int(np.argmax(sphere.vertices[:, 2])))[0]
    south = formwork.mesh_point_at_vertex(sphere, int(np.argmin(sphere.vertices[:, 2])))[0]
    upper = formwork.select_faces_inside_path(sphere, path, north)
    lower = formwork.select_faces_inside_path(sphere, path, south)
    assert len(upper) + len(lower) == sphere.num_faces and not set(upper) & set(lower)
    area = formwork.make_energy("energy.area")
    areas = formwork.face_areas(sphere)
    assert area.measure(sphere, faces=upper) == pytest.approx(areas[upper].sum(), rel=1e-12)
    assert area.measure(sphere, faces=upper) + area.measure(sphere, faces=lower) == pytest.approx(areas.sum(), rel=1e-12)
