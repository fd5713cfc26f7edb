# SPDX-License-Identifier: MIT
"""Geometry and topology against analytic fixtures whose exact values are known."""
import math

import numpy as np
import pytest

import formwork


def unit_rows(array):
    return np.linalg.norm(array, axis=1)


@pytest.mark.parametrize("radius", [0.5, 1.0, 3.0])
def test_icosphere_area_converges_to_sphere_area(radius):
    exact = 4.0 * math.pi * radius**2
    errors = []
    for subdivisions in range(6):
        sphere = formwork.icosphere(radius, subdivisions)
        assert sphere.num_vertices == 10 * 4**subdivisions + 2
        np.testing.assert_allclose(unit_rows(sphere.vertices), radius, rtol=1e-12)
        errors.append(abs(formwork.surface_area(sphere) - exact) / exact)
    # Inscribed triangles: area below the sphere's, error shrinking about 4x per subdivision.
    assert all(b < a for a, b in zip(errors, errors[1:]))
    assert errors[-1] < 2e-3
    assert errors[-2] / errors[-1] > 3.5


def test_uv_sphere_area_converges():
    exact = 4.0 * math.pi
    coarse = abs(formwork.surface_area(formwork.uv_sphere(1.0, 8, 16)) - exact)
    fine = abs(formwork.surface_area(formwork.uv_sphere(1.0, 64, 128)) - exact)
    assert fine < coarse / 10 and fine / exact < 1e-3


def test_face_areas_sum_to_surface_area():
    for mesh in (formwork.icosphere(1.0, 3), formwork.torus(2.0, 0.5, 32, 16),
                 formwork.plane_grid(2.0, 3.0, 4, 5)):
        areas = formwork.face_areas(mesh)
        assert areas.shape == (mesh.num_faces,)
        assert np.all(areas > 0)
        assert math.isclose(areas.sum(), formwork.surface_area(mesh), rel_tol=1e-12)


@pytest.mark.parametrize("mesh", [
    formwork.icosphere(2.0, 3),
    formwork.torus(2.0, 0.5, 24, 12),
    formwork.cylinder(1.0, 2.0, 5, 20),
    formwork.plane_grid(1.0, 1.0, 7, 3),
], ids=["icosphere", "torus", "cylinder", "plane"])
def test_barycentric_vertex_areas_sum_to_total_area(mesh):
    areas = formwork.barycentric_vertex_areas(mesh)
    assert areas.shape == (mesh.num_vertices,)
    assert np.all(areas > 0)
    assert math.isclose(areas.sum(), formwork.surface_area(mesh), rel_tol=1e-12)


def test_barycentric_area_of_isolated_vertex_is_zero():
    grid = formwork.plane_grid(1.0, 1.0, 2, 2)
    vertices = np.vstack([grid.vertices, [[5.0, 5.0, 5.0]]])
    mesh = formwork.Mesh(vertices, grid.faces)
    areas = formwork.barycentric_vertex_areas(mesh)
    assert areas[-1] == 0.0
    assert math.isclose(areas.sum(), 1.0, rel_tol=1e-12)
    np.testing.assert_array_equal(formwork.vertex_normals(mesh)[-1], [0.0, 0.0, 0.0])


def test_plane_grid_geometry():
    grid = formwork.plane_grid(2.0, 3.0, 4, 6)
    assert grid.num_vertices == 5 * 7 and grid.num_faces == 2 * 4 * 6
    assert math.isclose(formwork.surface_area(grid), 6.0, rel_tol=1e-12)
    np.testing.assert_allclose(formwork.face_normals(grid), [[0, 0, 1]] * grid.num_faces,
                               atol=1e-12)
    np.testing.assert_allclose(formwork.vertex_normals(grid), [[0, 0, 1]] * grid.num_vertices,
                               atol=1e-12)
    np.testing.assert_allclose(formwork.signed_dihedral_angles(grid), 0.0, atol=1e-12)
    low, high = formwork.bounding_box(grid)
    np.testing.assert_allclose(low, [0.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(high, [2.0, 3.0, 0.0], atol=1e-15)
    # Cells of 0.5 x 0.5 split along a diagonal: legs 0.5, diagonals 0.5 * sqrt(2).
    lengths = np.sort(formwork.edge_lengths(grid))
    assert lengths.shape == (grid.num_edges,)
    np.testing.assert_allclose(np.unique(lengths.round(12)), [0.5, 0.5 * math.sqrt(2)])


def test_inner_angles_sum_to_pi():
    for mesh in (formwork.icosphere(1.0, 2), formwork.torus(1.0, 0.3, 20, 10),
                 formwork.plane_grid(1.0, 2.0, 3, 3)):
        angles = formwork.inner_angles(mesh)
        assert angles.shape == (mesh.num_faces, 3)
        assert np.all(angles > 0)
        np.testing.assert_allclose(angles.sum(axis=1), math.pi, atol=1e-12)


def test_inner_angles_follow_face_vertex_order():
    # Right angle at vertex 0, 45 degrees at the others.
    mesh = formwork.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    np.testing.assert_allclose(formwork.inner_angles(mesh),
                               [[math.pi / 2, math.pi / 4, math.pi / 4]], atol=1e-15)
    rotated = formwork.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[1, 2, 0]])
    np.testing.assert_allclose(formwork.inner_angles(rotated),
                               [[math.pi / 4, math.pi / 4, math.pi / 2]], atol=1e-15)


def test_sphere_normals_are_unit_and_point_outward():
    sphere = formwork.icosphere(2.5, 3)
    vertices, faces = sphere.vertices, sphere.faces
    vertex_normals = formwork.vertex_normals(sphere)
    face_normals = formwork.face_normals(sphere)
    assert vertex_normals.shape == (sphere.num_vertices, 3)
    assert face_normals.shape == (sphere.num_faces, 3)
    np.testing.assert_allclose(unit_rows(vertex_normals), 1.0, rtol=1e-12)
    np.testing.assert_allclose(unit_rows(face_normals), 1.0, rtol=1e-12)
    radial = vertices / unit_rows(vertices)[:, None]
    assert np.min(np.sum(vertex_normals * radial, axis=1)) > 0.999
    centroids = vertices[faces].mean(axis=1)
    centroids /= unit_rows(centroids)[:, None]
    assert np.min(np.sum(face_normals * centroids, axis=1)) > 0.99


def test_torus_and_cylinder_normals_point_outward():
    torus = formwork.torus(2.0, 0.5, 32, 16)
    vertices = torus.vertices
    ring = vertices.copy()
    ring[:, 2] = 0.0
    ring *= (2.0 / unit_rows(ring))[:, None]  # nearest point on the tube's centre circle
    outward = (vertices - ring) / 0.5
    assert np.min(np.sum(formwork.vertex_normals(torus) * outward, axis=1)) > 0.99
    cylinder = formwork.cylinder(1.0, 2.0, 4, 24)
    radial = cylinder.vertices * [1.0, 1.0, 0.0]
    assert np.min(np.sum(formwork.face_normals(cylinder)
                         * radial[cylinder.faces].mean(axis=1), axis=1)) > 0.9


def test_dihedral_angles_positive_on_convex_shape():
    sphere = formwork.icosphere(1.0, 2)
    angles = formwork.signed_dihedral_angles(sphere)
    assert angles.shape == (sphere.num_edges,)
    assert np.all(angles > 0)
    assert np.all(angles < math.pi / 2)
    # The icosahedron's dihedral angle is arccos(-sqrt(5)/3); between normals: pi minus that.
    icosahedron = formwork.icosphere(1.0, 0)
    np.testing.assert_allclose(formwork.signed_dihedral_angles(icosahedron),
                               math.pi - math.acos(-math.sqrt(5) / 3), atol=1e-12)


def test_dihedral_angles_have_both_signs_on_a_torus():
    # The inner half of a torus is saddle-shaped: concave around the z axis.
    angles = formwork.signed_dihedral_angles(formwork.torus(2.0, 0.5, 32, 16))
    assert angles.min() < -1e-3 and angles.max() > 1e-3


def test_dihedral_angles_are_zero_on_boundary_edges():
    cylinder = formwork.cylinder(1.0, 1.0, 3, 12)
    angles = formwork.signed_dihedral_angles(cylinder)
    # 12 edges on each boundary circle; the angle across a vertical edge is 2 pi / 12.
    assert np.count_nonzero(np.abs(angles) < 1e-12) >= 24
    assert np.all(angles > -1e-12)
    assert np.isclose(angles.max(), 2 * math.pi / 12, rtol=1e-9)


def test_edge_lengths_of_icosahedron():
    radius = 2.0
    icosahedron = formwork.icosphere(radius, 0)
    assert icosahedron.num_edges == 30
    edge = radius * 4.0 / math.sqrt(10 + 2 * math.sqrt(5))
    np.testing.assert_allclose(formwork.edge_lengths(icosahedron), edge, rtol=1e-12)


def test_areas_scale_quadratically():
    sphere = formwork.icosphere(1.0, 2)
    big = formwork.Mesh(1e3 * sphere.vertices, sphere.faces)
    np.testing.assert_allclose(formwork.face_areas(big), 1e6 * formwork.face_areas(sphere),
                               rtol=1e-12)
    np.testing.assert_allclose(formwork.signed_dihedral_angles(big),
                               formwork.signed_dihedral_angles(sphere), atol=1e-12)


def test_cylinder_area_and_bounding_box():
    radius, height, segments = 1.5, 2.0, 24
    cylinder = formwork.cylinder(radius, height, 6, segments)
    # Planar quads: the lateral area of the inscribed prism, exactly.
    prism = segments * 2 * radius * math.sin(math.pi / segments) * height
    assert math.isclose(formwork.surface_area(cylinder), prism, rel_tol=1e-12)
    low, high = formwork.bounding_box(cylinder)
    assert low.shape == (3,) and high.shape == (3,)
    assert math.isclose(low[2], 0.0, abs_tol=1e-15) and math.isclose(high[2], height)
    assert high[0] <= radius + 1e-12 and low[0] >= -radius - 1e-12


def test_torus_area():
    major, minor = 2.0, 0.5
    exact = 4 * math.pi**2 * major * minor
    area = formwork.surface_area(formwork.torus(major, minor, 128, 64))
    assert abs(area - exact) / exact < 2e-3


def test_surface_of_revolution_matches_cylinder_and_vase():
    constant = formwork.surface_of_revolution(lambda z: 1.5, 0.0, 2.0, 6, 24)
    assert math.isclose(formwork.surface_area(constant),
                        formwork.surface_area(formwork.cylinder(1.5, 2.0, 6, 24)),
                        rel_tol=1e-12)
    assert len(formwork.boundary_loops(constant)) == 2
    # A cone frustum r = 1 + z on [0, 1]: lateral area pi (r0 + r1) * slant.
    cone = formwork.surface_of_revolution(lambda z: 1.0 + z, 0.0, 1.0, 20, 256)
    exact = math.pi * (1.0 + 2.0) * math.sqrt(2.0)
    assert abs(formwork.surface_area(cone) - exact) / exact < 1e-3
    radii = np.linalg.norm(cone.vertices[:, :2], axis=1)
    np.testing.assert_allclose(radii, 1.0 + cone.vertices[:, 2], rtol=1e-9)


def test_surface_of_revolution_propagates_callback_exception():
    def profile(z):
        raise KeyError("profile failed")

    with pytest.raises(KeyError, match="profile failed"):
        formwork.surface_of_revolution(profile, 0.0, 1.0, 4, 8)


def test_topology_of_fixtures():
    sphere = formwork.icosphere(1.0, 2)
    assert formwork.genus(sphere) == 0
    assert formwork.boundary_loops(sphere) == []
    assert formwork.connected_components(sphere) == 1
    torus = formwork.torus(1.0, 0.25, 24, 12)
    assert formwork.genus(torus) == 1
    assert formwork.boundary_loops(torus) == []
    assert torus.num_vertices - torus.num_edges + torus.num_faces == 0
    uv = formwork.uv_sphere(1.0, 8, 12)
    assert formwork.genus(uv) == 0 and formwork.boundary_loops(uv) == []


def test_cylinder_has_two_boundary_loops():
    segments = 18
    cylinder = formwork.cylinder(1.0, 2.0, 4, segments)
    loops = formwork.boundary_loops(cylinder)
    assert len(loops) == 2
    assert formwork.genus(cylinder) == 0
    vertices = cylinder.vertices
    heights = sorted(round(float(vertices[loop, 2].mean()), 12) for loop in loops)
    assert heights == [0.0, 2.0]
    for loop in loops:
        assert len(loop) == segments == len(set(loop))
        assert np.ptp(vertices[loop, 2]) < 1e-12
        # Consecutive loop vertices share an edge: neighbours on the circle.
        points = vertices[loop]
        steps = np.linalg.norm(points - np.roll(points, -1, axis=0), axis=1)
        np.testing.assert_allclose(steps, 2 * math.sin(math.pi / segments), rtol=1e-9)


def test_plane_grid_boundary_loop():
    grid = formwork.plane_grid(1.0, 1.0, 3, 5)
    loops = formwork.boundary_loops(grid)
    assert len(loops) == 1 and len(loops[0]) == 2 * (3 + 5)
    assert formwork.genus(grid) == 0


def test_connected_components_of_two_spheres():
    a = formwork.icosphere(1.0, 1)
    b = formwork.torus(1.0, 0.25, 12, 6)
    vertices = np.vstack([a.vertices, b.vertices + [5.0, 0.0, 0.0]])
    faces = np.vstack([a.faces, b.faces + a.num_vertices])
    both = formwork.Mesh(vertices, faces)
    assert formwork.connected_components(both) == 2
    assert formwork.genus(both) == 1
    assert math.isclose(formwork.surface_area(both),
                        formwork.surface_area(a) + formwork.surface_area(b), rel_tol=1e-12)
