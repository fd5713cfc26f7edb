// SPDX-License-Identifier: MIT
// Closest points on a triangle mesh, with a smooth normal there: the reference surface F of
// paneling (thesis 4.3.1: f_l, the closest point on F of a curve-network sample, and the
// normal n'_l along which the sample may move). Backed by CGAL's AABB tree.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "formwork/mesh.h"

namespace formwork {

/// The closest point on the surface to a query point.
struct SurfaceFoot {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  /// Unit normal at `point`: the barycentric interpolation of area-weighted vertex normals of
  /// the face containing it (continuous across edges), normalized; the face normal where that
  /// interpolation vanishes.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  int face = -1;
  double distance = 0.0;  ///< |query - point|
};

class ReferenceSurface {
 public:
  /// Builds the tree. Throws formwork::Error if the mesh has no face of positive area.
  explicit ReferenceSurface(const Mesh& mesh);
  ~ReferenceSurface();
  ReferenceSurface(ReferenceSurface&&) noexcept;
  ReferenceSurface& operator=(ReferenceSurface&&) noexcept;

  /// The closest point of the surface to `query` (finite). Safe to call from several threads
  /// at once (the tree is built and its distance acceleration prepared in the constructor).
  SurfaceFoot Closest(const Eigen::Vector3d& query) const;

  /// Length of the diagonal of the mesh's bounding box.
  double diagonal() const { return diagonal_; }

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
  double diagonal_ = 0.0;
};

}  // namespace formwork
