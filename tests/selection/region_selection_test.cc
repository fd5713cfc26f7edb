// SPDX-License-Identifier: MIT
// Vertex sets and face patches by region and by list, with counts and indices worked out by
// hand on a plane grid and by symmetry on an icosphere.
#include <algorithm>
#include <numeric>
#include <set>

#include <gtest/gtest.h>

#include "formwork/generators.h"
#include "formwork/selection.h"
#include "selection_test_util.h"

namespace formwork {
namespace {

using V = std::vector<int>;

// 10 x 10 cells over the unit square: vertex (i, j) at (i / 10, j / 10) has index 11 i + j;
// cell (i, j) holds faces 2 (10 i + j) and 2 (10 i + j) + 1.
Mesh Grid() { return MakePlaneGrid(1.0, 1.0, 10, 10); }

bool SortedUnique(const V& v) {
  return std::adjacent_find(v.begin(), v.end(), std::greater_equal<int>()) == v.end();
}

TEST(SelectVertices, BoxOnGrid) {
  const Mesh grid = Grid();
  // i in 2..5, j in 2..3.
  const V expected = {24, 25, 35, 36, 46, 47, 57, 58};
  EXPECT_EQ(SelectVerticesInBox(grid, {0.15, 0.15, -1}, {0.55, 0.35, 1}), expected);
  // Inclusive bounds: the box through the vertices selects the same ones.
  EXPECT_EQ(SelectVerticesInBox(grid, {0.2, 0.2, 0}, {0.5, 0.3, 0}), expected);
}

TEST(SelectVertices, SphereOnGrid) {
  // (di^2 + dj^2) / 100 <= 0.15^2: the 3 x 3 block around (5, 5).
  EXPECT_EQ(SelectVerticesInSphere(Grid(), {0.5, 0.5, 0}, 0.15),
            (V{48, 49, 50, 59, 60, 61, 70, 71, 72}));
}

TEST(SelectVertices, BelowPlaneOnGridIsStrict) {
  const Mesh grid = Grid();
  V first_four_columns(44);
  std::iota(first_four_columns.begin(), first_four_columns.end(), 0);
  EXPECT_EQ(SelectVerticesBelowPlane(grid, {0.33, 0, 0}, {2, 0, 0}), first_four_columns);
  // x = 0.3 lies on the plane: not below.
  EXPECT_EQ(SelectVerticesBelowPlane(grid, {0.3, 0, 0}, {1, 0, 0}).size(), 33u);
  const V above = SelectVerticesBelowPlane(grid, {0.3, 0, 0}, {-1, 0, 0});
  EXPECT_EQ(above.size(), 77u);
  EXPECT_EQ(above.front(), 44);
  EXPECT_TRUE(SortedUnique(above));
}

TEST(SelectVertices, IcosphereBySymmetry) {
  // Subdivision 2: 162 vertices, 16 on the great circle z = 0 (exactly), 73 on each side.
  const Mesh sphere = MakeIcosphere(1.0, 2);
  const V below = SelectVerticesBelowPlane(sphere, {0, 0, 0}, {0, 0, 1});
  const V above = SelectVerticesBelowPlane(sphere, {0, 0, 0}, {0, 0, -1});
  const V upper_box = SelectVerticesInBox(sphere, {-2, -2, 0}, {2, 2, 2});
  EXPECT_EQ(below.size(), 73u);
  EXPECT_EQ(above.size(), 73u);
  EXPECT_EQ(upper_box.size(), 89u);
  EXPECT_TRUE(SortedUnique(below) && SortedUnique(above) && SortedUnique(upper_box));
  std::set<int> all(below.begin(), below.end());
  all.insert(upper_box.begin(), upper_box.end());
  EXPECT_EQ(all.size(), 162u);  // below and the closed upper box are disjoint and cover all
  EXPECT_EQ(SelectVerticesInSphere(sphere, {0, 0, 0}, 1.0 + 1e-12).size(), 162u);
}

TEST(SelectVertices, SphereAroundAnIcosahedronCorner) {
  // Vertex 0 is an icosahedron corner: five neighbours at one edge length, the next ring at
  // more than 1.5 edge lengths.
  const Mesh sphere = MakeIcosphere(1.0, 2);
  const TriMesh& om = sphere.om();
  const TriMesh::VertexHandle corner(0);
  const double edge = (sphere.point(om.cvv_begin(corner)->idx()) - sphere.point(0)).norm();
  V ring = {0};
  for (const auto vh : om.vv_range(corner)) ring.push_back(vh.idx());
  std::sort(ring.begin(), ring.end());
  ASSERT_EQ(ring.size(), 6u);
  EXPECT_EQ(SelectVerticesInSphere(sphere, sphere.point(0), 1.2 * edge), ring);
  V fan;
  for (const auto fh : om.vf_range(corner)) fan.push_back(fh.idx());
  std::sort(fan.begin(), fan.end());
  EXPECT_EQ(SelectFacesInSphere(sphere, sphere.point(0), 1.2 * edge), fan);
}

TEST(SelectFaces, BoxAndSphereOnGrid) {
  const Mesh grid = Grid();
  // Cells (2..4, 2) lie inside the box of vertices i in 2..5, j in 2..3.
  EXPECT_EQ(SelectFacesInBox(grid, {0.15, 0.15, -1}, {0.55, 0.35, 1}), (V{44, 45, 64, 65, 84, 85}));
  // The 2 x 2 cells (4..5, 4..5) inside the 3 x 3 vertex block.
  EXPECT_EQ(SelectFacesInSphere(grid, {0.5, 0.5, 0}, 0.15),
            (V{88, 89, 90, 91, 108, 109, 110, 111}));
}

TEST(SelectByList, SortsRemovesDuplicatesAndChecksRange) {
  const Mesh grid = Grid();
  EXPECT_EQ(SelectVertices(grid, {5, 3, 5, 1, 120}), (V{1, 3, 5, 120}));
  EXPECT_EQ(SelectFaces(grid, {199, 0, 199}), (V{0, 199}));
  EXPECT_SELECTOR_ERROR(SelectVertices(grid, {3, 121}), "selector vertices",
                        "vertex 121 out of range, the mesh has 121 vertices");
  EXPECT_SELECTOR_ERROR(SelectVertices(grid, {-1}), "selector vertices", "vertex -1 out of range");
  EXPECT_SELECTOR_ERROR(SelectVertices(grid, {}), "selector vertices", "empty");
  EXPECT_SELECTOR_ERROR(SelectFaces(grid, {200}), "selector faces",
                        "face 200 out of range, the mesh has 200 faces");
  EXPECT_SELECTOR_ERROR(SelectFaces(grid, {}), "selector faces", "empty");
}

TEST(SelectRegion, EmptyOrInvalidSelectionsNameTheSelector) {
  const Mesh grid = Grid();
  EXPECT_SELECTOR_ERROR(SelectVerticesInBox(grid, {2, 2, 2}, {3, 3, 3}), "selector box",
                        "no vertex inside [2, 2, 2] to [3, 3, 3]");
  EXPECT_SELECTOR_ERROR(SelectVerticesInBox(grid, {1, 0, 0}, {0, 1, 1}), "selector box",
                        "exceeds max");
  EXPECT_SELECTOR_ERROR(SelectVerticesInBox(grid, {NAN, 0, 0}, {1, 1, 1}), "selector box",
                        "finite");
  EXPECT_SELECTOR_ERROR(SelectVerticesInSphere(grid, {0.5, 0.5, 0}, -1), "selector sphere",
                        "positive");
  EXPECT_SELECTOR_ERROR(SelectVerticesInSphere(grid, {0.55, 0.55, 0}, 0.01), "selector sphere",
                        "no vertex within 0.01 of [0.55, 0.55, 0]");
  EXPECT_SELECTOR_ERROR(SelectVerticesBelowPlane(grid, {0, 0, 0}, {0, 0, 0}),
                        "selector below_plane", "non-zero");
  EXPECT_SELECTOR_ERROR(SelectVerticesBelowPlane(grid, {0, 0, 0}, {1, 0, 0}),
                        "selector below_plane", "no vertex below");
  // A sphere holding vertices but no whole face.
  EXPECT_NO_THROW(SelectVerticesInSphere(grid, {0.5, 0.5, 0}, 0.11));
  EXPECT_SELECTOR_ERROR(SelectFacesInSphere(grid, {0.5, 0.5, 0}, 0.09), "selector face sphere",
                        "no face");
  EXPECT_SELECTOR_ERROR(SelectFacesInBox(grid, {0.15, 0.15, -1}, {0.25, 0.55, 1}),
                        "selector face box", "no face");
}

}  // namespace
}  // namespace formwork
