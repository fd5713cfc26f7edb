// SPDX-License-Identifier: MIT
// Points on a triangle mesh and piecewise linear paths through them (thesis Fig. 3.4, 3.16):
// what length, normal-curvature and path-curvature constraints are defined on.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "formwork/mesh.h"

namespace formwork {

/// A point on the surface: a face and barycentric coordinates with respect to the face's three
/// vertices in Mesh::faces() order (non-negative, summing to 1). Points on edges or at vertices
/// have zero coordinates; the point then moves only with the vertices of non-zero weight.
struct MeshPoint {
  int face = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3);

  /// Position on `mesh` at its current geometry.
  Eigen::Vector3d Position(const Mesh& mesh) const;
};

/// A polyline of surface points, open or closed (then the last point joins the first).
struct SurfacePath {
  std::vector<MeshPoint> points;
  bool closed = false;

  int num_segments() const {
    const int n = static_cast<int>(points.size());
    return n < 2 ? 0 : (closed ? n : n - 1);
  }
  /// Sum of segment lengths on `mesh` at its current geometry.
  double Length(const Mesh& mesh) const;
};

/// The MeshPoint at vertex `vertex`: one of its faces with coordinate 1 there. Throws
/// formwork::Error for an isolated vertex or an index out of range.
MeshPoint MeshPointAtVertex(const Mesh& mesh, int vertex);

}  // namespace formwork
