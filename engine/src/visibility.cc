// SPDX-License-Identifier: MIT
#include "formwork/visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "formwork/error.h"
#include "triangle_aabb_tree.h"

namespace formwork {
namespace {

using triangle_aabb::AabbTree;
using triangle_aabb::Kernel;
using triangle_aabb::ToPoint;
using triangle_aabb::Triangles;

// Share of a segment, measured from the point, left out of the occlusion test: the point lies
// on the surface, so without it the triangles under the point would always hide it.
constexpr double kSelfTolerance = 1e-4;

}  // namespace

std::vector<Eigen::Vector3d> SampleViewpoints(const std::vector<GroundPath>& paths, double spacing) {
  if (!(spacing > 0) || !std::isfinite(spacing)) {
    throw Error("viewpoints", fmt::format("the spacing must be > 0 and finite, got {}", spacing));
  }
  std::vector<Eigen::Vector3d> viewpoints;
  for (size_t p = 0; p < paths.size(); ++p) {
    const GroundPath& path = paths[p];
    const std::string where = fmt::format("ground path {}", p);
    if (path.points.size() < 2) {
      throw Error(where, fmt::format("needs at least 2 points, got {}", path.points.size()));
    }
    if (!(path.eye_height > 0) || !std::isfinite(path.eye_height)) {
      throw Error(where, fmt::format("the eye height must be > 0 and finite, got {}", path.eye_height));
    }
    for (const Eigen::Vector3d& point : path.points) {
      if (!point.allFinite()) throw Error(where, "has a non-finite point");
    }
    const Eigen::Vector3d eye(0, 0, path.eye_height);
    // Walk the polyline, emitting a viewpoint every `spacing` of arc length.
    double next = 0, walked = 0;
    for (size_t k = 0; k + 1 < path.points.size(); ++k) {
      const Eigen::Vector3d a = path.points[k], b = path.points[k + 1];
      const double length = (b - a).norm();
      while (next <= walked + length) {
        const double t = length > 0 ? (next - walked) / length : 0.0;
        viewpoints.push_back(a + t * (b - a) + eye);
        next += spacing;
        if (length == 0) break;
      }
      walked += length;
    }
    const Eigen::Vector3d last = path.points.back() + eye;
    if ((viewpoints.back() - last).norm() > 1e-9 * std::max(1.0, walked)) viewpoints.push_back(last);
  }
  return viewpoints;
}

PointVisibility ComputeVisibility(const Mesh& surface, const Eigen::MatrixX3d& points,
                                  const std::vector<Eigen::Vector3d>& viewpoints, int num_threads) {
  const Positions positions = surface.positions();
  const FaceIndices faces = surface.faces();
  Triangles triangles;
  triangles.reserve(static_cast<size_t>(faces.rows()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d a = positions.row(faces(f, 0)), b = positions.row(faces(f, 1)),
                          c = positions.row(faces(f, 2));
    if (!((b - a).cross(c - a).norm() > 0)) continue;
    triangles.emplace_back(ToPoint(a), ToPoint(b), ToPoint(c));
  }
  if (triangles.empty()) throw Error("visibility", "the surface has no face of positive area");
  AabbTree tree(triangles.cbegin(), triangles.cend());
  tree.build();  // built here, before the threads: queries on a built tree are read-only
  const Eigen::Vector3d low = positions.colwise().minCoeff().transpose();
  const Eigen::Vector3d high = positions.colwise().maxCoeff().transpose();
  const double tolerance = kSelfTolerance * (high - low).norm();

  const Eigen::Index n = points.rows();
  PointVisibility out;
  out.visibility = Eigen::VectorXd::Zero(n);
  out.nearest = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  if (viewpoints.empty() || n == 0) return out;
  const auto body = [&](const tbb::blocked_range<Eigen::Index>& range) {
    for (Eigen::Index i = range.begin(); i != range.end(); ++i) {
      const Eigen::Vector3d point = points.row(i).transpose();
      int seen = 0;
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& eye : viewpoints) {
        const Eigen::Vector3d to_eye = eye - point;
        const double distance = to_eye.norm();
        if (distance <= tolerance) {  // the eye is at the point: nothing can come between
          ++seen;
          nearest = std::min(nearest, distance);
          continue;
        }
        const Eigen::Vector3d end = point + (tolerance / distance) * to_eye;
        if (tree.do_intersect(Kernel::Segment_3(ToPoint(eye), ToPoint(end)))) continue;
        ++seen;
        nearest = std::min(nearest, distance);
      }
      out.visibility[i] = static_cast<double>(seen) / static_cast<double>(viewpoints.size());
      out.nearest[i] = nearest;
    }
  };
  tbb::task_arena arena(std::max(1, num_threads));
  arena.execute([&] { tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 64), body); });
  return out;
}

}  // namespace formwork
