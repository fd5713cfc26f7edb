// SPDX-License-Identifier: MIT
#include "formwork/reference_surface.h"

#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include "formwork/error.h"

namespace formwork {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using AabbTree = CGAL::AABB_tree<Traits>;

Kernel::Point_3 ToPoint(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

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
  return foot;
}

}  // namespace formwork
