// SPDX-License-Identifier: MIT
// Analytic fixture meshes whose exact geometry (area, curvature) is known, for tests and demos.
// All are consistently oriented with outward normals (closed shapes) or +z (the plane grid).
#pragma once

#include <functional>

#include "formwork/mesh.h"

namespace formwork {

/// Icosahedron subdivided `subdivisions` times (each step splits a triangle in four), vertices
/// projected to the sphere of `radius` around the origin. 10 * 4^s + 2 vertices.
Mesh MakeIcosphere(double radius, int subdivisions);

/// Latitude-longitude sphere: `rings` >= 2 bands from pole to pole and `segments` >= 3 around.
Mesh MakeUvSphere(double radius, int rings, int segments);

/// Open cylinder of `radius` around the z axis from z = 0 to z = `height`, `rings` >= 1 bands,
/// `segments` >= 3 around; two boundary loops.
Mesh MakeCylinder(double radius, double height, int rings, int segments);

/// Torus around the z axis: tube centre at distance `major_radius`, tube radius `minor_radius`
/// (< major). Genus 1.
Mesh MakeTorus(double major_radius, double minor_radius, int major_segments, int minor_segments);

/// Grid in the z = 0 plane over [0, size_x] x [0, size_y] with `nx` x `ny` cells, each cell
/// split into two triangles along alternating diagonals.
Mesh MakePlaneGrid(double size_x, double size_y, int nx, int ny);

/// Surface of revolution around the z axis of the profile r(z) for z in [z0, z1] (r > 0), with
/// `rings` bands and `segments` around; open at both ends (e.g. a vase).
Mesh MakeSurfaceOfRevolution(const std::function<double(double)>& radius_of_z, double z0,
                             double z1, int rings, int segments);

}  // namespace formwork
