// SPDX-License-Identifier: MIT
// Surface points (face + barycentric coordinates) and polylines through them: positions,
// lengths, and the surface point at a vertex.
#include "formwork/surface_path.h"

#include <string>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

Eigen::Vector3d MeshPoint::Position(const Mesh& mesh) const {
  if (face < 0 || face >= mesh.num_faces()) {
    throw Error("MeshPoint",
                fmt::format("face {} out of range, the mesh has {} faces", face, mesh.num_faces()));
  }
  const TriMesh& om = mesh.om();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int k = 0;
  // fv_range is the order of Mesh::faces(), which the barycentric coordinates refer to.
  for (const auto vh : om.fv_range(TriMesh::FaceHandle(face))) {
    const auto& p = om.point(vh);
    position += barycentric[k++] * Eigen::Vector3d(p[0], p[1], p[2]);
  }
  return position;
}

double SurfacePath::Length(const Mesh& mesh) const {
  const int n = static_cast<int>(points.size());
  if (n < 2) return 0.0;
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(n);
  for (const MeshPoint& point : points) positions.push_back(point.Position(mesh));
  double length = 0.0;
  for (int i = 0; i < num_segments(); ++i) length += (positions[(i + 1) % n] - positions[i]).norm();
  return length;
}

MeshPoint MeshPointAtVertex(const Mesh& mesh, int vertex) {
  if (vertex < 0 || vertex >= mesh.num_vertices()) {
    throw Error("MeshPointAtVertex", fmt::format("vertex {} out of range, the mesh has {} vertices",
                                                 vertex, mesh.num_vertices()));
  }
  const TriMesh& om = mesh.om();
  const TriMesh::VertexHandle vh(vertex);
  for (const auto fh : om.vf_range(vh)) {
    MeshPoint point;
    point.face = fh.idx();
    int k = 0;
    for (const auto corner : om.fv_range(fh)) {
      point.barycentric[k++] = corner == vh ? 1.0 : 0.0;
    }
    return point;
  }
  throw Error("MeshPointAtVertex",
              fmt::format("vertex {} is isolated (it belongs to no face)", vertex));
}

}  // namespace formwork
