// SPDX-License-Identifier: MIT
// Defect finding on raw triangle lists.
#include "formwork/mesh_defects.h"

#include <gtest/gtest.h>

#include "formwork/generators.h"

namespace formwork {
namespace {

TEST(MeshDefects, CleanMeshHasNone) {
  const Mesh sphere = MakeIcosphere(1.0, 2);
  EXPECT_FALSE(FindMeshDefects(sphere.positions(), sphere.faces()).any());
}

TEST(MeshDefects, FindsEachKind) {
  Positions p(7, 3);
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 9, 9, 9, 2, 0, 0;
  FaceIndices f(5, 3);
  f << 0, 1, 2,   // fine
      1, 0, 3,    // fine, shares edge 0-1
      0, 4, 1,    // third face on edge 0-1: non-manifold
      2, 0, 1,    // same vertices as face 0: duplicate
      1, 6, 3;    // collinear: zero area (1, 6 and 3 are not collinear) -> replaced below
  f.row(4) << 0, 6, 1;  // (0,0,0), (2,0,0), (1,0,0) are collinear
  const MeshDefects d = FindMeshDefects(p, f);
  EXPECT_EQ(d.non_manifold_faces, (std::vector<int>{2, 4}));
  EXPECT_EQ(d.non_manifold_edges, 1);
  EXPECT_EQ(d.duplicate_faces, std::vector<int>{3});
  EXPECT_EQ(d.zero_area_faces, std::vector<int>{4});
  EXPECT_EQ(d.isolated_vertices, std::vector<int>{5});
}

TEST(MeshDefects, InconsistentOrientationIsNonManifold) {
  Positions p(4, 3);
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0;
  FaceIndices f(2, 3);
  f << 0, 1, 2, 0, 1, 3;  // both use the directed edge 0 -> 1
  EXPECT_EQ(FindMeshDefects(p, f).non_manifold_faces, std::vector<int>{1});
}

TEST(MeshDefects, ZeroAreaThresholdIsRelativeToScale) {
  Positions p(3, 3);
  p << 0, 0, 0, 1e-6, 0, 0, 0, 1e-6, 0;  // a tiny but perfectly good triangle
  FaceIndices f(1, 3);
  f << 0, 1, 2;
  EXPECT_TRUE(FindMeshDefects(p, f).zero_area_faces.empty());
}

}  // namespace
}  // namespace formwork
