// SPDX-License-Identifier: MIT
// MeshPoint positions in Mesh::faces() order, path lengths open and closed, points at vertices.
#include "formwork/surface_path.h"

#include <gtest/gtest.h>

#include "formwork/generators.h"
#include "selection_test_util.h"

namespace formwork {
namespace {

TEST(MeshPoint, BarycentricCoordinatesFollowFacesOrder) {
  const Mesh mesh = MakeTorus(2.0, 0.5, 7, 5);
  const FaceIndices faces = mesh.faces();
  const Eigen::Vector3d w(0.2, 0.3, 0.5);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const MeshPoint point{f, w};
    const Eigen::Vector3d expected = w[0] * mesh.point(faces(f, 0)) +
                                     w[1] * mesh.point(faces(f, 1)) +
                                     w[2] * mesh.point(faces(f, 2));
    EXPECT_LT((point.Position(mesh) - expected).norm(), 1e-15) << "face " << f;
  }
}

TEST(MeshPoint, AtVertexSitsExactlyOnTheVertex) {
  const Mesh mesh = MakeIcosphere(1.5, 2);
  const FaceIndices faces = mesh.faces();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const MeshPoint point = MeshPointAtVertex(mesh, v);
    ASSERT_GE(point.face, 0);
    int k = -1;
    EXPECT_EQ(point.barycentric.maxCoeff(&k), 1.0);
    EXPECT_EQ(point.barycentric.sum(), 1.0);
    EXPECT_EQ(faces(point.face, k), v);
    EXPECT_EQ(point.Position(mesh), mesh.point(v));
    EXPECT_EQ(testing::VertexOf(mesh, point), v);
  }
}

TEST(SurfacePath, LengthOpenAndClosed) {
  // One 0.25 x 0.5 cell of a grid: its four corners are vertices 0, 1, 4, 3 (index i * 3 + j).
  const Mesh mesh = MakePlaneGrid(0.5, 1.0, 2, 2);
  SurfacePath path;
  for (int v : {0, 1, 4, 3}) path.points.push_back(MeshPointAtVertex(mesh, v));
  EXPECT_EQ(path.num_segments(), 3);
  EXPECT_DOUBLE_EQ(path.Length(mesh), 0.5 + 0.25 + 0.5);
  path.closed = true;
  EXPECT_EQ(path.num_segments(), 4);
  EXPECT_DOUBLE_EQ(path.Length(mesh), 1.5);
  SurfacePath single;
  single.points.push_back(MeshPointAtVertex(mesh, 4));
  single.closed = true;
  EXPECT_EQ(single.num_segments(), 0);
  EXPECT_EQ(single.Length(mesh), 0.0);
}

TEST(SurfacePath, LengthFollowsTheGeometry) {
  Mesh mesh = MakePlaneGrid(1.0, 1.0, 4, 4);
  SurfacePath path;
  path.points = {MeshPointAtVertex(mesh, 0), MeshPointAtVertex(mesh, 24)};
  EXPECT_DOUBLE_EQ(path.Length(mesh), std::sqrt(2.0));
  mesh.SetPositions(mesh.positions() * 3.0);
  EXPECT_DOUBLE_EQ(path.Length(mesh), 3 * std::sqrt(2.0));
}

TEST(SurfacePath, Errors) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 2, 2);
  EXPECT_SELECTOR_ERROR(MeshPointAtVertex(grid, 9), "MeshPointAtVertex", "vertex 9 out of range");
  EXPECT_SELECTOR_ERROR(MeshPointAtVertex(grid, -1), "MeshPointAtVertex", "vertex -1 out of range");
  EXPECT_SELECTOR_ERROR((MeshPoint{18, {1, 0, 0}}.Position(grid)), "MeshPoint",
                        "face 18 out of range");
  // A mesh with an unreferenced vertex 3.
  Positions p(4, 3);
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5;
  FaceIndices f(1, 3);
  f << 0, 1, 2;
  const Mesh with_isolated = Mesh::FromArrays(p, f);
  EXPECT_SELECTOR_ERROR(MeshPointAtVertex(with_isolated, 3), "MeshPointAtVertex", "isolated");
}

}  // namespace
}  // namespace formwork
