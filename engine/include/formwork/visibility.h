// SPDX-License-Identifier: MIT
// How visible points of a design surface are from people walking along ground paths (thesis
// 4.4, Fig. 4.14): viewpoints at eye height along polylines, and for every point the share of
// viewpoints with an unoccluded line of sight to it and the distance to the nearest of those.
// Occlusion is tested against the surface itself by segment queries on a CGAL AABB tree.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "formwork/mesh.h"

namespace formwork {

/// A path people walk along: a polyline of ground points (>= 2, model coordinates, metres)
/// and the height of their eyes above it, along +z (metres, > 0).
struct GroundPath {
  std::vector<Eigen::Vector3d> points;
  double eye_height = 1.7;
};

/// Viewpoints along the paths: on each path, points at arc-length steps of `spacing` (metres,
/// > 0) from its first point, and its last point, each raised by the path's eye height along
/// +z. A path of zero length gives one viewpoint. Throws formwork::Error for a path with fewer
/// than 2 points, a non-positive eye height or spacing, or non-finite coordinates.
std::vector<Eigen::Vector3d> SampleViewpoints(const std::vector<GroundPath>& paths, double spacing);

/// Visibility of each point from a set of viewpoints.
struct PointVisibility {
  /// Per point: the share of viewpoints that see it, in [0, 1] (0 without viewpoints).
  Eigen::VectorXd visibility;
  /// Per point: the distance (metres) from the point to the nearest viewpoint that sees it;
  /// +infinity where no viewpoint does.
  Eigen::VectorXd nearest;
};

/// For every row of `points` (#P x 3, on or near `surface`) and every viewpoint: the viewpoint
/// sees the point when the segment from the viewpoint to the point meets no triangle of
/// `surface`, the last 1e-4 of the surface's bounding-box diagonal before the point excepted
/// (so the triangles the point lies on do not hide it). Either side of the surface counts.
/// The AABB tree is built once, then queried on `num_threads` threads (>= 1). Throws
/// formwork::Error if the surface has no face of positive area.
PointVisibility ComputeVisibility(const Mesh& surface, const Eigen::MatrixX3d& points,
                                  const std::vector<Eigen::Vector3d>& viewpoints, int num_threads = 2);

}  // namespace formwork
