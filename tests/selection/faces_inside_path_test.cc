// SPDX-License-Identifier: MIT
// Patches cut out by edge paths: both sides of a closed loop on a sphere add up to the whole
// surface, an open path across a grid cuts it in two exact halves, and bad boundaries fail.
#include <algorithm>
#include <cstdio>
#include <numeric>

#include <gtest/gtest.h>

#include "formwork/generators.h"
#include "formwork/selection.h"
#include "selection_test_util.h"

namespace formwork {
namespace {

int NearestVertex(const Mesh& mesh, const Eigen::Vector3d& p) {
  int best = 0;
  for (int v = 1; v < mesh.num_vertices(); ++v) {
    if ((mesh.point(v) - p).norm() < (mesh.point(best) - p).norm()) best = v;
  }
  return best;
}

TEST(SelectFacesInsidePath, BothSidesOfAnEquatorLoop) {
  const Mesh sphere = MakeIcosphere(1.0, 3);
  std::vector<int> picks;
  for (const Eigen::Vector3d d : {Eigen::Vector3d(1, 0, 0.05), Eigen::Vector3d(0, 1, -0.05),
                                  Eigen::Vector3d(-1, 0, 0.05), Eigen::Vector3d(0, -1, -0.05)}) {
    picks.push_back(NearestVertex(sphere, d));
  }
  const SurfacePath loop = ShortestSurfacePath(sphere, picks, true);
  ASSERT_TRUE(testing::RunsAlongEdges(sphere, loop));
  const int north = MeshPointAtVertex(sphere, NearestVertex(sphere, {0, 0, 1})).face;
  const int south = MeshPointAtVertex(sphere, NearestVertex(sphere, {0, 0, -1})).face;
  const std::vector<int> upper = SelectFacesInsidePath(sphere, loop, north);
  const std::vector<int> lower = SelectFacesInsidePath(sphere, loop, south);
  std::printf("equator loop of %zu vertices: %zu + %zu of %d faces\n", loop.points.size(),
              upper.size(), lower.size(), sphere.num_faces());
  EXPECT_EQ(static_cast<int>(upper.size() + lower.size()), sphere.num_faces());
  std::vector<int> both;
  std::set_intersection(upper.begin(), upper.end(), lower.begin(), lower.end(),
                        std::back_inserter(both));
  EXPECT_TRUE(both.empty());
  EXPECT_TRUE(std::is_sorted(upper.begin(), upper.end()));
  EXPECT_NEAR(upper.size() / double(sphere.num_faces()), 0.5, 0.1);
  // Any face of a side selects that same side.
  EXPECT_EQ(SelectFacesInsidePath(sphere, loop, upper[upper.size() / 2]), upper);
  EXPECT_EQ(SelectFacesInsidePath(sphere, loop, lower.back()), lower);
}

TEST(SelectFacesInsidePath, OpenPathAcrossAGridCutsItInTwo) {
  // The column x = 0.5 from (5, 0) to (5, 10) joins the boundary to itself: the faces of the
  // cells with i < 5 are 0 .. 99.
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 10, 10);
  const SurfacePath cut = ShortestSurfacePath(grid, {55, 65}, false);
  ASSERT_EQ(cut.points.size(), 11u);
  std::vector<int> left(100);
  std::iota(left.begin(), left.end(), 0);
  EXPECT_EQ(SelectFacesInsidePath(grid, cut, 7), left);
  EXPECT_EQ(SelectFacesInsidePath(grid, cut, 150).front(), 100);
}

TEST(SelectFacesInsidePath, Errors) {
  const Mesh sphere = MakeIcosphere(1.0, 2);
  const std::string where = "selector inside_path";
  const SurfacePath loop = ShortestSurfacePath(sphere, {0, 3, 9}, true);
  EXPECT_SELECTOR_ERROR(SelectFacesInsidePath(sphere, loop, 320), where,
                        "seed face 320 out of range");
  EXPECT_SELECTOR_ERROR(SelectFacesInsidePath(sphere, loop, -1), where, "seed face -1");
  // An open path on a closed surface separates nothing.
  const SurfacePath open = ShortestSurfacePath(sphere, {0, 3}, false);
  EXPECT_SELECTOR_ERROR(SelectFacesInsidePath(sphere, open, 0), where, "does not separate");
  SurfacePath jump;
  jump.points = {MeshPointAtVertex(sphere, 0), MeshPointAtVertex(sphere, 3)};
  EXPECT_SELECTOR_ERROR(SelectFacesInsidePath(sphere, jump, 0), where,
                        "vertices 0 and 3 are not joined by a mesh edge");
  const Mesh cylinder = MakeCylinder(1.0, 2.0, 4, 16);
  const SurfacePath section = PlaneSection(cylinder, {0, 0, 0.7}, {0, 0, 1});
  EXPECT_SELECTOR_ERROR(SelectFacesInsidePath(cylinder, section, 0), where,
                        "boundary point 0 is not at a vertex");
  SurfacePath single;
  single.points = {MeshPointAtVertex(sphere, 5)};
  single.closed = true;
  EXPECT_SELECTOR_ERROR(SelectFacesInsidePath(sphere, single, 0), where, "1 distinct vertices");
}

}  // namespace
}  // namespace formwork
