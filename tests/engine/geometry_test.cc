// SPDX-License-Identifier: MIT
// Geometry helpers on analytic shapes with known answers, and under scaling.
#include "formwork/geometry.h"

#include <cmath>

#include <gtest/gtest.h>

#include "formwork/generators.h"

namespace formwork {
namespace {

Mesh RightTriangle() {
  Positions p(3, 3);
  p << 0, 0, 0, 2, 0, 0, 0, 1, 0;
  FaceIndices f(1, 3);
  f << 0, 1, 2;
  return Mesh::FromArrays(p, f);
}

TEST(Geometry, TriangleAreasAnglesNormalsAndLengths) {
  const Mesh mesh = RightTriangle();
  EXPECT_DOUBLE_EQ(FaceAreas(mesh)[0], 1.0);
  const auto angles = InnerAngles(mesh);
  EXPECT_NEAR(angles(0, 0), M_PI / 2, 1e-15);
  EXPECT_NEAR(angles(0, 1), std::atan(0.5), 1e-15);
  EXPECT_NEAR(angles.row(0).sum(), M_PI, 1e-15);
  EXPECT_TRUE(FaceNormals(mesh).row(0).isApprox(Eigen::RowVector3d(0, 0, 1)));
  EXPECT_TRUE(VertexNormals(mesh).row(1).isApprox(Eigen::RowVector3d(0, 0, 1)));
  Eigen::VectorXd lengths = EdgeLengths(mesh);
  std::sort(lengths.data(), lengths.data() + lengths.size());
  EXPECT_NEAR(lengths[0], 1.0, 1e-15);
  EXPECT_NEAR(lengths[1], 2.0, 1e-15);
  EXPECT_NEAR(lengths[2], std::sqrt(5.0), 1e-15);
}

TEST(Geometry, BarycentricAreasAreAThirdOfIncidentFaces) {
  const Mesh mesh = RightTriangle();
  const Eigen::VectorXd areas = BarycentricVertexAreas(mesh);
  for (int v = 0; v < 3; ++v) EXPECT_NEAR(areas[v], 1.0 / 3.0, 1e-15);
  const Mesh torus = MakeTorus(3.0, 1.0, 40, 20);
  EXPECT_NEAR(BarycentricVertexAreas(torus).sum(), SurfaceArea(torus), 1e-10);
}

TEST(Geometry, SphereAreaConvergesToFourPiRSquared) {
  const double radius = 0.5;
  double previous_error = 1e9;
  for (int level = 1; level <= 5; ++level) {
    const double error = std::abs(SurfaceArea(MakeIcosphere(radius, level)) - 4 * M_PI * radius * radius);
    EXPECT_LT(error, previous_error / 3.5) << "level " << level;  // second order: ~4x per level
    previous_error = error;
  }
  EXPECT_LT(previous_error, 2e-3);
}

TEST(Geometry, VertexNormalsPointOutwardOnSphereAndTorus) {
  const Mesh sphere = MakeIcosphere(2.0, 3);
  const auto normals = VertexNormals(sphere);
  const Positions p = sphere.positions();
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    EXPECT_NEAR(normals.row(v).norm(), 1.0, 1e-12);
    EXPECT_GT(normals.row(v).dot(p.row(v).normalized()), 0.999);
  }
  const Mesh torus = MakeTorus(3.0, 1.0, 48, 24);
  const auto torus_normals = VertexNormals(torus);
  const Positions q = torus.positions();
  for (int v = 0; v < torus.num_vertices(); ++v) {
    const Eigen::Vector3d point = q.row(v);
    Eigen::Vector3d centre(point.x(), point.y(), 0);
    centre = 3.0 * centre.normalized();
    EXPECT_GT(torus_normals.row(v).dot((point - centre).normalized()), 0.99);
  }
}

TEST(Geometry, DihedralAnglesPositiveOnConvexAndMatchAnalyticValue) {
  // A regular icosahedron: every dihedral angle between normals is pi - acos(-sqrt(5)/3).
  const Mesh icosahedron = MakeIcosphere(1.0, 0);
  const Eigen::VectorXd angles = SignedDihedralAngles(icosahedron);
  const double expected = M_PI - std::acos(-std::sqrt(5.0) / 3.0);
  for (int e = 0; e < angles.size(); ++e) EXPECT_NEAR(angles[e], expected, 1e-12);
}

TEST(Geometry, DihedralAnglesNegativeOnConcaveCrease) {
  // A V-shaped valley: two faces meeting along the y axis, both rising away from it.
  Positions p(4, 3);
  p << 0, 0, 0, 0, 1, 0, 1, 0, 1, -1, 0, 1;
  FaceIndices f(2, 3);
  f << 0, 2, 1, 0, 1, 3;  // normals point up (+z side)
  const Mesh valley = Mesh::FromArrays(p, f);
  const Eigen::VectorXd angles = SignedDihedralAngles(valley);
  int interior = 0;
  for (int e = 0; e < angles.size(); ++e) {
    if (angles[e] != 0.0) {
      EXPECT_NEAR(angles[e], -M_PI / 2, 1e-12);
      ++interior;
    }
  }
  EXPECT_EQ(interior, 1);
  // Flipping the orientation turns the valley into a ridge seen from the other side.
  FaceIndices flipped = f;
  flipped.col(1).swap(flipped.col(2));
  const Eigen::VectorXd ridge = SignedDihedralAngles(Mesh::FromArrays(p, flipped));
  EXPECT_NEAR(ridge.maxCoeff(), M_PI / 2, 1e-12);
}

TEST(Geometry, ScalesAsLengthsAndAreasShould) {
  const Mesh mesh = MakeTorus(3.0, 1.0, 20, 10);
  for (double s : {1e-3, 1e3}) {
    Mesh scaled = mesh;
    scaled.SetPositions(mesh.positions() * s);
    EXPECT_NEAR(SurfaceArea(scaled) / SurfaceArea(mesh), s * s, 1e-9 * s * s);
    EXPECT_NEAR(EdgeLengths(scaled).sum() / EdgeLengths(mesh).sum(), s, 1e-9 * s);
    EXPECT_LT((InnerAngles(scaled) - InnerAngles(mesh)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((SignedDihedralAngles(scaled) - SignedDihedralAngles(mesh)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Geometry, BoundingBox) {
  const BoundingBox box = ComputeBoundingBox(MakePlaneGrid(3.0, 2.0, 3, 2));
  EXPECT_TRUE(box.min.isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(box.diagonal().isApprox(Eigen::Vector3d(3, 2, 0)));
  const BoundingBox empty = ComputeBoundingBox(Mesh());
  EXPECT_TRUE(empty.diagonal().isZero());
}

TEST(Geometry, ZeroAreaFaceGivesZeroNormalAndFiniteAngles) {
  Positions p(3, 3);
  p << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  FaceIndices f(1, 3);
  f << 0, 1, 2;
  const Mesh flat = Mesh::FromArrays(p, f);
  EXPECT_EQ(FaceAreas(flat)[0], 0.0);
  EXPECT_TRUE(FaceNormals(flat).row(0).isZero());
  EXPECT_TRUE(InnerAngles(flat).allFinite());
  EXPECT_TRUE(VertexNormals(flat).allFinite());
}

}  // namespace
}  // namespace formwork
