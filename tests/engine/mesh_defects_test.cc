// SPDX-License-Identifier: MIT
// Defect finding on raw triangle lists.
#include "formwork/mesh_defects.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <utility>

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

// The definition FindMeshDefects implements, written the plain way (ordered maps of edges,
// faces in file order): the fast version must agree with it exactly.
MeshDefects ReferenceDefects(const Positions& positions, const FaceIndices& faces) {
  MeshDefects defects;
  const double diagonal_squared =
      (positions.colwise().maxCoeff() - positions.colwise().minCoeff()).squaredNorm();
  std::vector<bool> used(positions.rows(), false);
  std::set<std::array<int, 3>> vertex_sets;
  std::map<std::pair<int, int>, int> directed, undirected;
  std::set<std::pair<int, int>> bad_edges;
  for (int f = 0; f < faces.rows(); ++f) {
    const int a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
    used[a] = used[b] = used[c] = true;
    const Eigen::Vector3d pa = positions.row(a), pb = positions.row(b), pc = positions.row(c);
    if (a == b || b == c || a == c || 0.5 * (pb - pa).cross(pc - pa).norm() <= 1e-14 * diagonal_squared) {
      defects.zero_area_faces.push_back(f);
    }
    std::array<int, 3> key{a, b, c};
    std::sort(key.begin(), key.end());
    if (!vertex_sets.insert(key).second) {
      defects.duplicate_faces.push_back(f);
      continue;
    }
    if (a == b || b == c || a == c) continue;
    const std::pair<int, int> edges[3] = {{a, b}, {b, c}, {c, a}};
    bool manifold = true;
    for (const auto& e : edges) {
      const auto unordered = std::minmax(e.first, e.second);
      if (directed[e] >= 1 || undirected[unordered] >= 2) {
        manifold = false;
        bad_edges.insert(unordered);
      }
    }
    if (!manifold) {
      defects.non_manifold_faces.push_back(f);
      continue;
    }
    for (const auto& e : edges) {
      ++directed[e];
      ++undirected[std::minmax(e.first, e.second)];
    }
  }
  defects.non_manifold_edges = static_cast<int>(bad_edges.size());
  for (int v = 0; v < positions.rows(); ++v) {
    if (!used[v]) defects.isolated_vertices.push_back(v);
  }
  return defects;
}

TEST(MeshDefects, AgreesWithThePlainDefinitionOnRandomSoups) {
  // Few vertices and many faces, so every kind of defect occurs often: repeated and flipped
  // faces, edges with three or more faces, repeated indices, collinear corners, unused vertices.
  std::mt19937 random(7);
  int totals[5] = {0, 0, 0, 0, 0};
  for (int trial = 0; trial < 200; ++trial) {
    const int num_vertices = 4 + trial % 13;
    Positions p(num_vertices, 3);
    std::uniform_int_distribution<int> coordinate(0, 2);  // a 3x3x3 grid: collinear triples
    for (int v = 0; v < num_vertices; ++v) {
      for (int k = 0; k < 3; ++k) p(v, k) = coordinate(random);
    }
    const int num_faces = 1 + trial % 23;
    FaceIndices f(num_faces, 3);
    std::uniform_int_distribution<int> vertex(0, num_vertices - 1);
    for (int face = 0; face < num_faces; ++face) {
      for (int k = 0; k < 3; ++k) f(face, k) = vertex(random);
    }
    const MeshDefects fast = FindMeshDefects(p, f);
    const MeshDefects plain = ReferenceDefects(p, f);
    ASSERT_EQ(fast.zero_area_faces, plain.zero_area_faces) << "trial " << trial;
    ASSERT_EQ(fast.duplicate_faces, plain.duplicate_faces) << "trial " << trial;
    ASSERT_EQ(fast.non_manifold_faces, plain.non_manifold_faces) << "trial " << trial;
    ASSERT_EQ(fast.non_manifold_edges, plain.non_manifold_edges) << "trial " << trial;
    ASSERT_EQ(fast.isolated_vertices, plain.isolated_vertices) << "trial " << trial;
    totals[0] += static_cast<int>(plain.zero_area_faces.size());
    totals[1] += static_cast<int>(plain.duplicate_faces.size());
    totals[2] += static_cast<int>(plain.non_manifold_faces.size());
    totals[3] += plain.non_manifold_edges;
    totals[4] += static_cast<int>(plain.isolated_vertices.size());
  }
  std::printf("defects over the soups: %d zero-area, %d duplicate, %d non-manifold faces, "
              "%d non-manifold edges, %d isolated vertices\n",
              totals[0], totals[1], totals[2], totals[3], totals[4]);
  // The soups must exercise every kind, or the comparison proves little.
  for (int total : totals) EXPECT_GT(total, 10);
}

TEST(MeshDefects, AgreesWithThePlainDefinitionOnAMeshWithDefectsAdded) {
  const Mesh sphere = MakeIcosphere(1.0, 3);
  FaceIndices f(sphere.faces().rows() + 3, 3);
  f.topRows(sphere.faces().rows()) = sphere.faces();
  const Eigen::Index n = sphere.faces().rows();
  f.row(n) = sphere.faces().row(5).reverse();  // the same vertex set, flipped: a duplicate
  f.row(n + 1) << sphere.faces()(9, 0), sphere.faces()(9, 1), sphere.faces()(40, 2);  // a third face on an edge
  f.row(n + 2) << sphere.faces()(11, 0), sphere.faces()(11, 0), sphere.faces()(11, 1);
  const MeshDefects fast = FindMeshDefects(sphere.positions(), f);
  const MeshDefects plain = ReferenceDefects(sphere.positions(), f);
  EXPECT_EQ(fast.duplicate_faces, plain.duplicate_faces);
  EXPECT_EQ(fast.non_manifold_faces, plain.non_manifold_faces);
  EXPECT_EQ(fast.non_manifold_edges, plain.non_manifold_edges);
  EXPECT_EQ(fast.zero_area_faces, plain.zero_area_faces);
  EXPECT_EQ(fast.duplicate_faces, std::vector<int>{static_cast<int>(n)});
  EXPECT_EQ(fast.zero_area_faces, std::vector<int>{static_cast<int>(n + 2)});
  EXPECT_FALSE(fast.non_manifold_faces.empty());
}

}  // namespace
}  // namespace formwork
