// SPDX-License-Identifier: MIT
// Shortest edge paths against optima known exactly (grid diagonals, octile distances, an
// all-pairs Floyd-Warshall reference), the sphere's geodesic pi r, closed paths and errors.
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "formwork/generators.h"
#include "formwork/selection.h"
#include "selection_test_util.h"

namespace formwork {
namespace {

TEST(ShortestSurfacePath, GridDiagonalIsStraight) {
  // Cells (i, i) are split along their (+1, +1) diagonal, so the optimum is the straight line.
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 8, 8);
  const SurfacePath path = ShortestSurfacePath(grid, {0, 80}, false);
  ASSERT_EQ(path.points.size(), 9u);
  for (int i = 0; i <= 8; ++i) EXPECT_EQ(testing::VertexOf(grid, path.points[i]), 10 * i);
  EXPECT_NEAR(path.Length(grid), std::sqrt(2.0), 1e-14);
  EXPECT_FALSE(path.closed);
}

TEST(ShortestSurfacePath, GridOctileOptimum) {
  // The alternating diagonals give every vertex with i + j even all four diagonal edges and
  // every other vertex none. From an even vertex the octile route (diagonal steps first, then
  // axis steps) exists and is optimal: h (max - min + sqrt(2) min) of |di|, |dj|.
  const int n = 8;
  const double h = 1.0 / n;
  const Mesh grid = MakePlaneGrid(1.0, 1.0, n, n);
  const int i0 = 2, j0 = 4, start = i0 * (n + 1) + j0;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const int target = i * (n + 1) + j;
      if (target == start) continue;
      const int a = std::abs(i - i0), b = std::abs(j - j0);
      const double optimum =
          h * (std::max(a, b) - std::min(a, b) + std::sqrt(2.0) * std::min(a, b));
      const SurfacePath path = ShortestSurfacePath(grid, {start, target}, false);
      EXPECT_NEAR(path.Length(grid), optimum, 1e-13) << "to (" << i << ", " << j << ")";
      EXPECT_TRUE(testing::RunsAlongEdges(grid, path));
      EXPECT_EQ(testing::VertexOf(grid, path.points.front()), start);
      EXPECT_EQ(testing::VertexOf(grid, path.points.back()), target);
    }
  }
}

TEST(ShortestSurfacePath, MatchesFloydWarshallOnATorus) {
  const Mesh torus = MakeTorus(2.0, 0.7, 9, 6);
  const int n = torus.num_vertices();
  const TriMesh& om = torus.om();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, inf));
  for (int v = 0; v < n; ++v) d[v][v] = 0;
  for (const auto eh : om.edges()) {
    const auto heh = om.halfedge_handle(eh, 0);
    const int a = om.from_vertex_handle(heh).idx(), b = om.to_vertex_handle(heh).idx();
    d[a][b] = d[b][a] = (torus.point(a) - torus.point(b)).norm();
  }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (a == b) continue;
      const SurfacePath path = ShortestSurfacePath(torus, {a, b}, false);
      ASSERT_NEAR(path.Length(torus), d[a][b], 1e-12) << a << " -> " << b;
      ASSERT_TRUE(testing::RunsAlongEdges(torus, path));
    }
  }
}

TEST(ShortestSurfacePath, IcosphereAntipodesStayAboveHalfCircumference) {
  // Vertices 0 and 3 of the icosahedron are antipodal at every subdivision. Edge paths are
  // never shorter than the great half circle pi r here, but they do not converge to it: the
  // optimum follows the arcs of three icosahedron edges (0 -> 1 -> 9 -> 3, each spanning
  // theta = acos(1 / sqrt(5))), subdivided into 2^s equal chords, so it tends to
  // 3 theta r = 1.0572 pi r from below. That is the metric bias of graph distances on a
  // triangulation, not a bug: exact geodesics would need paths through face interiors.
  const double r = 2.0, theta = std::acos(1 / std::sqrt(5.0));
  double previous = 0;
  for (int s = 0; s <= 5; ++s) {
    const Mesh sphere = MakeIcosphere(r, s);
    ASSERT_LT((sphere.point(0) + sphere.point(3)).norm(), 1e-12);
    const double length = ShortestSurfacePath(sphere, {0, 3}, false).Length(sphere);
    const double route = 3 * std::pow(2.0, s) * 2 * r * std::sin(theta / std::pow(2.0, s + 1));
    std::printf("icosphere s=%d (%d vertices): antipodal path %.9f, edge-arc route %.9f, pi r %.6f "
                "(excess %.3e)\n",
                s, sphere.num_vertices(), length, route, M_PI * r, length / (M_PI * r) - 1);
    EXPECT_NEAR(length, route, 1e-12);
    EXPECT_GT(length, M_PI * r);
    EXPECT_GT(length, previous);
    EXPECT_LT(length, 3 * theta * r);
    previous = length;
  }
  EXPECT_NEAR(previous, 3 * theta * r, 1e-3);
}

TEST(ShortestSurfacePath, MultipleVerticesJoinLegs) {
  const Mesh sphere = MakeIcosphere(1.0, 3);
  const int a = 0, b = 3, c = 9;
  auto leg = [&](int x, int y) {
    return ShortestSurfacePath(sphere, {x, y}, false).Length(sphere);
  };
  const SurfacePath open = ShortestSurfacePath(sphere, {a, b, c}, false);
  EXPECT_NEAR(open.Length(sphere), leg(a, b) + leg(b, c), 1e-12);
  EXPECT_TRUE(testing::RunsAlongEdges(sphere, open));
  bool passes_b = false;
  for (const MeshPoint& p : open.points) passes_b = passes_b || testing::VertexOf(sphere, p) == b;
  EXPECT_TRUE(passes_b);
  // Repeated vertices add nothing.
  EXPECT_EQ(ShortestSurfacePath(sphere, {a, a, b, b, c}, false).points.size(), open.points.size());
}

TEST(ShortestSurfacePath, ClosedPath) {
  const Mesh sphere = MakeIcosphere(1.0, 3);
  const int a = 0, b = 3, c = 9;
  auto leg = [&](int x, int y) {
    return ShortestSurfacePath(sphere, {x, y}, false).Length(sphere);
  };
  const SurfacePath loop = ShortestSurfacePath(sphere, {a, b, c}, true);
  EXPECT_TRUE(loop.closed);
  EXPECT_NE(testing::VertexOf(sphere, loop.points.front()),
            testing::VertexOf(sphere, loop.points.back()));
  EXPECT_EQ(testing::VertexOf(sphere, loop.points.front()), a);
  EXPECT_EQ(loop.num_segments(), static_cast<int>(loop.points.size()));
  EXPECT_NEAR(loop.Length(sphere), leg(a, b) + leg(b, c) + leg(c, a), 1e-12);
  EXPECT_TRUE(testing::RunsAlongEdges(sphere, loop));  // including the closing edge
  // Listing the first vertex again at the end changes nothing.
  EXPECT_EQ(ShortestSurfacePath(sphere, {a, b, c, a}, true).points.size(), loop.points.size());
}

TEST(ShortestSurfacePath, Errors) {
  const Mesh a = MakeTorus(2.0, 0.5, 8, 5);
  Positions p(2 * a.num_vertices() + 1, 3);
  p << a.positions(), (a.positions().rowwise() + Eigen::RowVector3d(10, 0, 0)),
      Eigen::RowVector3d(0, 0, 5);
  FaceIndices f(2 * a.num_faces(), 3);
  f << a.faces(), (a.faces().array() + a.num_vertices()).matrix();
  const Mesh two = Mesh::FromArrays(p, f);
  const std::string where = "selector shortest_path";
  EXPECT_SELECTOR_ERROR(ShortestSurfacePath(two, {0, 40}, false), where,
                        "vertices 0 and 40 are not connected");
  EXPECT_SELECTOR_ERROR(ShortestSurfacePath(two, {0, 80}, false), where, "vertex 80 is isolated");
  EXPECT_SELECTOR_ERROR(ShortestSurfacePath(two, {0, 81}, false), where, "vertex 81 out of range");
  EXPECT_SELECTOR_ERROR(ShortestSurfacePath(two, {0}, false), where, "at least 2 vertices");
  EXPECT_SELECTOR_ERROR(ShortestSurfacePath(two, {3, 3}, false), where, "1 distinct point");
  // Two neighbours cannot make a closed path.
  EXPECT_SELECTOR_ERROR(ShortestSurfacePath(two, {0, 1}, true), where, "too few for a closed path");
}

}  // namespace
}  // namespace formwork
