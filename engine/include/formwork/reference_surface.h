// SPDX-License-Identifier: MIT
// Closest points on a triangle mesh, with a smooth normal there: the reference surface F of
// paneling (thesis 4.3.1: f_l, the closest point on F of a curve-network sample, and the
// normal n'_l along which the sample may move). Backed by CGAL's AABB tree. F may also be the
// limit surface of a subdivision cage (subdivision_surface.h): the tree of its tessellation
// then gives the start and Newton on the limit patches the foot point.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "formwork/mesh.h"

namespace formwork {

class SubdivisionSurface;

/// The closest point on the surface to a query point.
struct SurfaceFoot {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  /// Unit normal at `point`: the barycentric interpolation of area-weighted vertex normals of
  /// the face containing it (continuous across edges), normalized; the face normal where that
  /// interpolation vanishes. On a subdivision surface: the limit normal du x dv, normalized.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  /// The mesh face `point` lies on; on a subdivision surface, the triangle of its tessellation
  /// mesh nearest to `point` (which lies on the limit surface, off the triangle by at most the
  /// tessellation's deviation).
  int face = -1;
  double distance = 0.0;  ///< |query - point|
  /// On a subdivision surface: the ptex face and its parameters (u, v) of `point`; -1 otherwise.
  int ptex_face = -1;
  double u = 0.0, v = 0.0;
};

class ReferenceSurface {
 public:
  /// Builds the tree. Throws formwork::Error if the mesh has no face of positive area.
  explicit ReferenceSurface(const Mesh& mesh);
  /// The limit surface of `limit` (not null): closest points are exact on the limit surface
  /// (to the Newton tolerance of SubdivisionSurface::Options), searched from the AABB tree of
  /// limit->tessellation().mesh. Every ptex face with a tessellation triangle within the
  /// start distance plus twice the tessellation's deviation of the query is tried, so the
  /// foot is the global closest point, not only the one on the patch under the start.
  explicit ReferenceSurface(std::shared_ptr<const SubdivisionSurface> limit);
  ~ReferenceSurface();
  ReferenceSurface(ReferenceSurface&&) noexcept;
  ReferenceSurface& operator=(ReferenceSurface&&) noexcept;

  /// The closest point of the surface to `query` (finite). Safe to call from several threads
  /// at once (the tree is built and its distance acceleration prepared in the constructor).
  SurfaceFoot Closest(const Eigen::Vector3d& query) const;

  /// Length of the diagonal of the mesh's bounding box.
  double diagonal() const { return diagonal_; }
  /// The subdivision surface, or null for a triangle mesh.
  const SubdivisionSurface* limit_surface() const { return limit_.get(); }

 private:
  struct Tree;
  SurfaceFoot ClosestOnLimit(const Eigen::Vector3d& query, const SurfaceFoot& start) const;

  std::unique_ptr<Tree> tree_;
  std::shared_ptr<const SubdivisionSurface> limit_;
  double diagonal_ = 0.0;
};

}  // namespace formwork
