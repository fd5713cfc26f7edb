// SPDX-License-Identifier: MIT
// formwork::Mesh: construction from arrays, validation, positions and attributes.
#include "formwork/mesh.h"

#include <gtest/gtest.h>

#include "formwork/generators.h"
#include "test_files.h"

namespace formwork {
namespace {

Positions Square() {
  Positions p(4, 3);
  p << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  return p;
}

FaceIndices TwoTriangles() {
  FaceIndices f(2, 3);
  f << 0, 1, 2, 0, 2, 3;
  return f;
}

TEST(Mesh, RoundTripsArrays) {
  const Mesh mesh = Mesh::FromArrays(Square(), TwoTriangles());
  EXPECT_EQ(mesh.num_vertices(), 4);
  EXPECT_EQ(mesh.num_faces(), 2);
  EXPECT_EQ(mesh.num_edges(), 5);
  EXPECT_EQ(mesh.positions(), Square());
  EXPECT_EQ(mesh.faces(), TwoTriangles());
}

TEST(Mesh, RefusesOutOfRangeIndex) {
  FaceIndices f = TwoTriangles();
  f(1, 2) = 7;
  EXPECT_FORMWORK_ERROR(Mesh::FromArrays(Square(), f, "square"),
                        "square: face 1 references vertex 7, but there are 4 vertices");
}

TEST(Mesh, RefusesNonFiniteCoordinate) {
  Positions p = Square();
  p(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FORMWORK_ERROR(Mesh::FromArrays(p, TwoTriangles()), "vertex 2 has a non-finite coordinate");
}

TEST(Mesh, RefusesRepeatedVertexInFace) {
  FaceIndices f = TwoTriangles();
  f(0, 1) = 0;
  EXPECT_FORMWORK_ERROR(Mesh::FromArrays(Square(), f), "face 0 repeats a vertex");
}

TEST(Mesh, RefusesOrSkipsNonManifoldFace) {
  Positions p(5, 3);
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  FaceIndices f(3, 3);
  f << 0, 1, 2, 1, 0, 3, 0, 1, 4;  // a third face on edge 0-1
  EXPECT_FORMWORK_ERROR(Mesh::FromArrays(p, f), "face 2 (0 1 4) makes an edge non-manifold");
  std::vector<int> rejected;
  const Mesh mesh = Mesh::FromArrays(p, f, "mesh", &rejected);
  EXPECT_EQ(mesh.num_faces(), 2);
  EXPECT_EQ(rejected, std::vector<int>{2});
}

TEST(Mesh, SetPositionsChecksShapeAndValues) {
  Mesh mesh = Mesh::FromArrays(Square(), TwoTriangles());
  Positions moved = Square() * 2.0;
  mesh.SetPositions(moved);
  EXPECT_EQ(mesh.positions(), moved);
  EXPECT_FORMWORK_ERROR(mesh.SetPositions(Positions(3, 3)), "got 3 rows for a mesh with 4 vertices");
  moved(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_FORMWORK_ERROR(mesh.SetPositions(moved), "non-finite");
}

TEST(Mesh, StoresNamedAttributes) {
  Mesh mesh = Mesh::FromArrays(Square(), TwoTriangles());
  mesh.SetVertexAttribute("weight", Eigen::VectorXd::LinSpaced(4, 0, 3));
  mesh.SetFaceAttribute("threshold", Eigen::Vector2d(0.5, 1.5));
  EXPECT_TRUE(mesh.HasVertexAttribute("weight"));
  EXPECT_DOUBLE_EQ(mesh.VertexAttribute("weight")[3], 3.0);
  EXPECT_DOUBLE_EQ(mesh.FaceAttribute("threshold")[1], 1.5);
  EXPECT_EQ(mesh.VertexAttributeNames(), std::vector<std::string>{"weight"});
  EXPECT_FORMWORK_ERROR(mesh.SetVertexAttribute("bad", Eigen::VectorXd(3)),
                        "vertex attribute 'bad': has 3 values, the mesh has 4");
  EXPECT_FORMWORK_ERROR(mesh.VertexAttribute("missing"), "no such attribute");
  mesh.RemoveVertexAttribute("weight");
  EXPECT_FALSE(mesh.HasVertexAttribute("weight"));
}

TEST(Mesh, CopiesDeeply) {
  Mesh a = MakeIcosphere(1.0, 1);
  Mesh b = a;
  Positions moved = b.positions() * 3.0;
  b.SetPositions(moved);
  EXPECT_NEAR(a.positions().row(0).norm(), 1.0, 1e-12);
  EXPECT_NEAR(b.positions().row(0).norm(), 3.0, 1e-12);
}

}  // namespace
}  // namespace formwork
