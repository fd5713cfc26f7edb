// SPDX-License-Identifier: MIT
// Per-element geometric measures of a triangle mesh, used by every energy and report.
// All functions take the mesh's current positions; shapes are given as `#V`, `#F`, `#E`.
#pragma once

#include <Eigen/Core>

#include "formwork/mesh.h"

namespace formwork {

/// `#F` triangle areas.
Eigen::VectorXd FaceAreas(const Mesh& mesh);

/// `#V` barycentric vertex areas: one third of the area of each incident triangle (thesis
/// Fig. 3.4). They sum to the surface area; isolated vertices get 0.
Eigen::VectorXd BarycentricVertexAreas(const Mesh& mesh);

/// `#F x 3` inner angles in radians; column k is the angle at the face's k-th vertex (the order
/// of Mesh::faces()). Degenerate triangles get angles that still sum to pi where defined, and
/// 0 where an edge has zero length.
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> InnerAngles(const Mesh& mesh);

/// `#F x 3` unit face normals (right-hand rule on the vertex order); zero for zero-area faces.
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> FaceNormals(const Mesh& mesh);

/// `#V x 3` unit vertex normals: incident face normals weighted by the inner angle at the
/// vertex; zero for isolated vertices.
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> VertexNormals(const Mesh& mesh);

/// `#E` edge lengths, in OpenMesh edge order.
Eigen::VectorXd EdgeLengths(const Mesh& mesh);

/// `#E` signed dihedral angles in radians: the angle between the normals of the two faces of an
/// edge, positive where the crease is convex and negative where concave (the sign convention
/// of beta(e) in the curvature tensor, 3.13). 0 on boundary edges.
Eigen::VectorXd SignedDihedralAngles(const Mesh& mesh);

/// Axis-aligned bounding box of the vertices (min, max). Both are zero for an empty mesh.
struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d diagonal() const { return max - min; }
};
BoundingBox ComputeBoundingBox(const Mesh& mesh);

/// Sum of face areas.
double SurfaceArea(const Mesh& mesh);

}  // namespace formwork
