// SPDX-License-Identifier: MIT
// Per-element geometric measures: areas, angles, normals, edge lengths, dihedral angles.
#include "formwork/geometry.h"

#include <array>
#include <cmath>

namespace formwork {

namespace {

using RowMatrix3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

Eigen::Vector3d ToEigen(const TriMesh::Point& p) { return {p[0], p[1], p[2]}; }

std::array<Eigen::Vector3d, 3> Corners(const TriMesh& om, TriMesh::FaceHandle fh) {
  std::array<Eigen::Vector3d, 3> corners;
  int k = 0;
  for (const auto vh : om.fv_range(fh)) corners[k++] = ToEigen(om.point(vh));
  return corners;
}

// Unnormalized normal, length = twice the area.
Eigen::Vector3d AreaVector(const std::array<Eigen::Vector3d, 3>& c) {
  return (c[1] - c[0]).cross(c[2] - c[0]);
}

// Angle between two vectors by atan2, accurate for angles near 0 and pi (acos is not).
double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double sine = a.cross(b).norm();
  const double cosine = a.dot(b);
  if (sine == 0.0 && cosine == 0.0) return 0.0;  // a zero-length edge
  return std::atan2(sine, cosine);
}

}  // namespace

Eigen::VectorXd FaceAreas(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  Eigen::VectorXd areas(mesh.num_faces());
  for (const auto fh : om.faces()) areas[fh.idx()] = 0.5 * AreaVector(Corners(om, fh)).norm();
  return areas;
}

Eigen::VectorXd BarycentricVertexAreas(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  const Eigen::VectorXd face_areas = FaceAreas(mesh);
  Eigen::VectorXd areas = Eigen::VectorXd::Zero(mesh.num_vertices());
  for (const auto fh : om.faces()) {
    for (const auto vh : om.fv_range(fh)) areas[vh.idx()] += face_areas[fh.idx()] / 3.0;
  }
  return areas;
}

RowMatrix3 InnerAngles(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  RowMatrix3 angles(mesh.num_faces(), 3);
  for (const auto fh : om.faces()) {
    const auto c = Corners(om, fh);
    for (int k = 0; k < 3; ++k) {
      angles(fh.idx(), k) = AngleBetween(c[(k + 1) % 3] - c[k], c[(k + 2) % 3] - c[k]);
    }
  }
  return angles;
}

RowMatrix3 FaceNormals(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  RowMatrix3 normals = RowMatrix3::Zero(mesh.num_faces(), 3);
  for (const auto fh : om.faces()) {
    const Eigen::Vector3d n = AreaVector(Corners(om, fh));
    const double length = n.norm();
    if (length > 0.0) normals.row(fh.idx()) = n / length;
  }
  return normals;
}

RowMatrix3 VertexNormals(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  const RowMatrix3 face_normals = FaceNormals(mesh);
  const RowMatrix3 angles = InnerAngles(mesh);
  RowMatrix3 normals = RowMatrix3::Zero(mesh.num_vertices(), 3);
  for (const auto fh : om.faces()) {
    int k = 0;
    for (const auto vh : om.fv_range(fh)) {
      normals.row(vh.idx()) += angles(fh.idx(), k++) * face_normals.row(fh.idx());
    }
  }
  for (int v = 0; v < normals.rows(); ++v) {
    const double length = normals.row(v).norm();
    if (length > 0.0) normals.row(v) /= length;
  }
  return normals;
}

Eigen::VectorXd EdgeLengths(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  Eigen::VectorXd lengths(mesh.num_edges());
  for (const auto eh : om.edges()) {
    const auto heh = om.halfedge_handle(eh, 0);
    lengths[eh.idx()] =
        (ToEigen(om.point(om.to_vertex_handle(heh))) - ToEigen(om.point(om.from_vertex_handle(heh))))
            .norm();
  }
  return lengths;
}

Eigen::VectorXd SignedDihedralAngles(const Mesh& mesh) {
  const TriMesh& om = mesh.om();
  const RowMatrix3 normals = FaceNormals(mesh);
  Eigen::VectorXd angles = Eigen::VectorXd::Zero(mesh.num_edges());
  for (const auto eh : om.edges()) {
    if (om.is_boundary(eh)) continue;
    const auto heh = om.halfedge_handle(eh, 0);
    const Eigen::Vector3d n0 = normals.row(om.face_handle(heh).idx());
    const Eigen::Vector3d n1 = normals.row(om.opposite_face_handle(heh).idx());
    Eigen::Vector3d edge =
        ToEigen(om.point(om.to_vertex_handle(heh))) - ToEigen(om.point(om.from_vertex_handle(heh)));
    const double length = edge.norm();
    if (length == 0.0) continue;
    edge /= length;
    // The face of heh lies to the left of the edge (counter-clockwise): on a convex crease the
    // normal turns from n0 to n1 counter-clockwise about the edge direction.
    angles[eh.idx()] = std::atan2(n0.cross(n1).dot(edge), n0.dot(n1));
  }
  return angles;
}

BoundingBox ComputeBoundingBox(const Mesh& mesh) {
  BoundingBox box;
  if (mesh.empty()) return box;
  const Positions p = mesh.positions();
  box.min = p.colwise().minCoeff().transpose();
  box.max = p.colwise().maxCoeff().transpose();
  return box;
}

double SurfaceArea(const Mesh& mesh) { return FaceAreas(mesh).sum(); }

}  // namespace formwork
