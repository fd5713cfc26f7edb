// SPDX-License-Identifier: MIT
// Selectors: how users name vertex sets, face patches and surface paths. The CLI's constraints
// file, the Python module and the GUI all build their selections with these functions.
// Every selector returns indices sorted ascending without duplicates, and throws formwork::Error
// naming the selector and the problem if the selection is empty or its arguments are invalid.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "formwork/mesh.h"
#include "formwork/surface_path.h"

namespace formwork {

// ---- Vertex sets (fixed sets, position constraints)

/// Vertices with min <= p <= max componentwise.
std::vector<int> SelectVerticesInBox(const Mesh& mesh, const Eigen::Vector3d& min,
                                     const Eigen::Vector3d& max);
/// Vertices with (p - point) . normal < 0 (strictly below the plane; normal need not be unit).
std::vector<int> SelectVerticesBelowPlane(const Mesh& mesh, const Eigen::Vector3d& point,
                                          const Eigen::Vector3d& normal);
/// Vertices within `radius` of `center` (Euclidean).
std::vector<int> SelectVerticesInSphere(const Mesh& mesh, const Eigen::Vector3d& center, double radius);
/// Checks an explicit list (range, duplicates removed, sorted).
std::vector<int> SelectVertices(const Mesh& mesh, const std::vector<int>& vertices);

// ---- Face patches (area constraints)

/// Faces whose three vertices are all within `radius` of `center`.
std::vector<int> SelectFacesInSphere(const Mesh& mesh, const Eigen::Vector3d& center, double radius);
/// Faces whose three vertices are all inside the box.
std::vector<int> SelectFacesInBox(const Mesh& mesh, const Eigen::Vector3d& min, const Eigen::Vector3d& max);
/// Checks an explicit list of faces.
std::vector<int> SelectFaces(const Mesh& mesh, const std::vector<int>& faces);
/// The faces reachable from `seed_face` without crossing `boundary` (a closed path made of mesh
/// edges, e.g. from ShortestSurfacePath with closed = true). Throws if the path does not
/// separate the surface (the flood reaches every face).
std::vector<int> SelectFacesInsidePath(const Mesh& mesh, const SurfacePath& boundary, int seed_face);

// ---- Surface paths (length, normal curvature, path curvature)

/// Joins consecutive `vertices` by shortest paths along mesh edges (Dijkstra on edge lengths);
/// closed joins the last to the first. The result's points sit at vertices.
SurfacePath ShortestSurfacePath(const Mesh& mesh, const std::vector<int>& vertices, bool closed);

/// The section of the mesh with the plane through `point` with `normal`: the connected
/// polyline (closed loop, or open where it meets a boundary) nearest to `point`. Points lie on
/// edges (barycentric coordinates with one zero).
SurfacePath PlaneSection(const Mesh& mesh, const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

}  // namespace formwork
