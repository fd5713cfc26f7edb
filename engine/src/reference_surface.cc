// SPDX-License-Identifier: MIT
#include "formwork/reference_surface.h"

#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <vector>

#include "formwork/error.h"
#include "formwork/subdivision_surface.h"
#include "triangle_aabb_tree.h"

namespace formwork {
namespace {

using triangle_aabb::AabbTree;
using triangle_aabb::Kernel;
using triangle_aabb::Primitive;
using triangle_aabb::ToPoint;
using triangle_aabb::Triangles;

}  // namespace

struct ReferenceSurface::Tree {
  Triangles triangles;
  std::vector<int> faces;               // triangle -> mesh face (zero-area faces are left out)
  Eigen::MatrixX3d positions;
  Eigen::Matrix<int, Eigen::Dynamic, 3> corners;
  Eigen::MatrixX3d vertex_normals;
  Eigen::MatrixX3d face_normals;
  AabbTree tree;
};

ReferenceSurface::ReferenceSurface(const Mesh& mesh) : tree_(std::make_unique<Tree>()) {
  Tree& t = *tree_;
  const Positions positions = mesh.positions();
  const FaceIndices faces = mesh.faces();
  t.positions = positions;
  t.corners = faces;
  t.vertex_normals = Eigen::MatrixX3d::Zero(positions.rows(), 3);
  t.face_normals = Eigen::MatrixX3d::Zero(faces.rows(), 3);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d a = positions.row(faces(f, 0)), b = positions.row(faces(f, 1)),
                          c = positions.row(faces(f, 2));
    const Eigen::Vector3d doubled_area_normal = (b - a).cross(c - a);
    const double norm = doubled_area_normal.norm();
    if (!(norm > 0)) continue;
    t.face_normals.row(f) = doubled_area_normal / norm;
    for (int k = 0; k < 3; ++k) t.vertex_normals.row(faces(f, k)) += doubled_area_normal.transpose();
    t.triangles.emplace_back(ToPoint(a), ToPoint(b), ToPoint(c));
    t.faces.push_back(static_cast<int>(f));
  }
  if (t.triangles.empty()) throw Error("reference surface", "has no face of positive area");
  for (Eigen::Index v = 0; v < t.vertex_normals.rows(); ++v) {
    const double norm = t.vertex_normals.row(v).norm();
    if (norm > 0) t.vertex_normals.row(v) /= norm;
  }
  t.tree.insert(t.triangles.cbegin(), t.triangles.cend());
  t.tree.build();
  t.tree.accelerate_distance_queries();
  diagonal_ = (positions.colwise().maxCoeff() - positions.colwise().minCoeff()).norm();
}

ReferenceSurface::ReferenceSurface(std::shared_ptr<const SubdivisionSurface> limit)
    : ReferenceSurface(limit ? limit->tessellation().mesh : throw Error("reference surface", "no subdivision surface")) {
  limit_ = std::move(limit);
}

ReferenceSurface::~ReferenceSurface() = default;
ReferenceSurface::ReferenceSurface(ReferenceSurface&&) noexcept = default;
ReferenceSurface& ReferenceSurface::operator=(ReferenceSurface&&) noexcept = default;

SurfaceFoot ReferenceSurface::Closest(const Eigen::Vector3d& query) const {
  const Tree& t = *tree_;
  const auto hit = t.tree.closest_point_and_primitive(ToPoint(query));
  const int triangle = static_cast<int>(hit.second - t.triangles.cbegin());
  const int face = t.faces[triangle];
  SurfaceFoot foot;
  foot.point = Eigen::Vector3d(hit.first.x(), hit.first.y(), hit.first.z());
  foot.face = face;
  foot.distance = (query - foot.point).norm();
  // Barycentric coordinates of the foot in its triangle, for the interpolated normal.
  const Eigen::Vector3d a = t.positions.row(t.corners(face, 0)), b = t.positions.row(t.corners(face, 1)),
                        c = t.positions.row(t.corners(face, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double denominator = n.squaredNorm();
  const double wa = (c - b).cross(foot.point - b).dot(n) / denominator;
  const double wb = (a - c).cross(foot.point - c).dot(n) / denominator;
  const double wc = 1.0 - wa - wb;
  const Eigen::Vector3d interpolated = wa * t.vertex_normals.row(t.corners(face, 0)).transpose() +
                                       wb * t.vertex_normals.row(t.corners(face, 1)).transpose() +
                                       wc * t.vertex_normals.row(t.corners(face, 2)).transpose();
  const double norm = interpolated.norm();
  foot.normal = norm > 1e-12 ? Eigen::Vector3d(interpolated / norm) : Eigen::Vector3d(t.face_normals.row(face));
  return limit_ ? ClosestOnLimit(query, foot) : foot;
}

SurfaceFoot ReferenceSurface::ClosestOnLimit(const Eigen::Vector3d& query, const SurfaceFoot& start) const {
  const Tree& t = *tree_;
  const LimitTessellation& tessellation = limit_->tessellation();
  // The limit point with the parameters of the tessellation point nearest to the query is at
  // most start.distance + deviation away, and every limit point that close has a tessellation
  // point within the deviation of it: the candidates are the triangles meeting the box of
  // half-size start.distance + 2 deviation (deviation with a safety factor of 2, since it is
  // measured at a few points per triangle).
  const double reach = start.distance + 4.0 * tessellation.max_deviation + 1e-9 * limit_->diagonal();
  const CGAL::Bbox_3 box(query.x() - reach, query.y() - reach, query.z() - reach, query.x() + reach,
                         query.y() + reach, query.z() + reach);
  std::vector<Primitive::Id> hits;
  t.tree.all_intersected_primitives(box, std::back_inserter(hits));
  // Per ptex face, the start on its nearest candidate triangle: the parameters of the closest
  // point of that triangle, interpolated barycentrically from its corners.
  struct Start {
    double distance;
    Eigen::Vector2d uv;
  };
  std::map<int, Start> starts;
  const Kernel::Point_3 q = ToPoint(query);
  const auto project = Kernel().construct_projected_point_3_object();
  for (const Primitive::Id& id : hits) {
    const int triangle = static_cast<int>(id - t.triangles.cbegin());
    const int face = t.faces[triangle];
    const Kernel::Point_3 c = project(*id, q);
    const Eigen::Vector3d p(c.x(), c.y(), c.z());
    const double distance = (p - query).norm();
    const int ptex = tessellation.triangle_faces[face];
    auto found = starts.find(ptex);
    if (found != starts.end() && found->second.distance <= distance) continue;
    const Eigen::Vector3d a = t.positions.row(t.corners(face, 0)), b = t.positions.row(t.corners(face, 1)),
                          e = t.positions.row(t.corners(face, 2));
    const Eigen::Vector3d n = (b - a).cross(e - a);
    const double wa = (e - b).cross(p - b).dot(n) / n.squaredNorm();
    const double wb = (a - e).cross(p - e).dot(n) / n.squaredNorm();
    const double wc = 1.0 - wa - wb;
    const auto& uv = tessellation.triangle_parameters.row(face);
    starts[ptex] = {distance, Eigen::Vector2d(wa * uv[0] + wb * uv[2] + wc * uv[4], wa * uv[1] + wb * uv[3] + wc * uv[5])};
  }
  SurfaceFoot best = start;
  best.distance = std::numeric_limits<double>::infinity();
  for (const auto& [ptex, s] : starts) {
    const LimitFoot foot = limit_->ClosestOnFace(query, ptex, s.uv[0], s.uv[1]);
    if (foot.distance < best.distance) {
      best.point = foot.point;
      best.normal = foot.normal;
      best.distance = foot.distance;
      best.ptex_face = foot.ptex_face;
      best.u = foot.u;
      best.v = foot.v;
    }
  }
  if (!std::isfinite(best.distance)) return start;  // no candidate: cannot happen (start's own triangle)
  // The tessellation triangle nearest to the limit foot, for callers that interpolate over the
  // tessellation mesh.
  const auto hit = t.tree.closest_point_and_primitive(ToPoint(best.point));
  best.face = t.faces[static_cast<int>(hit.second - t.triangles.cbegin())];
  return best;
}

}  // namespace formwork
