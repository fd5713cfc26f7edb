// SPDX-License-Identifier: MIT
// The selectors on the 37.7k-vertex bunny: a plane section through its middle, a shortest
// path between far vertices, a patch cut by a loop; timed, since they must stay O(n log n).
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "formwork/geometry.h"
#include "formwork/mesh_io.h"
#include "formwork/selection.h"
#include "selection_test_util.h"

namespace formwork {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

class Bunny : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string path = std::string(FORMWORK_TEST_MESH_DIR) + "/bunny00.off";
    ASSERT_TRUE(std::filesystem::exists(path))
        << path << " (install libcgal-demo: scripts/setup.sh)";
    mesh_ = new Mesh(ReadMesh(path));
  }
  static void TearDownTestSuite() { delete mesh_; }
  static Mesh* mesh_;
};
Mesh* Bunny::mesh_ = nullptr;

TEST_F(Bunny, PlaneSectionThroughTheMiddleIsAClosedLoop) {
  const Mesh& bunny = *mesh_;
  const BoundingBox box = ComputeBoundingBox(bunny);
  const Eigen::Vector3d center = (box.min + box.max) / 2;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d normal = Eigen::Vector3d::Unit(axis);
    const auto start = std::chrono::steady_clock::now();
    const SurfacePath loop = PlaneSection(bunny, center, normal);
    const double seconds = Seconds(start);
    std::printf("bunny (%d vertices) section normal to axis %d: %zu points, length %.4f, %.4f s\n",
                bunny.num_vertices(), axis, loop.points.size(), loop.Length(bunny), seconds);
    EXPECT_TRUE(loop.closed);
    EXPECT_GT(loop.points.size(), 50u);
    for (const MeshPoint& p : loop.points) {
      ASSERT_LT(std::abs((p.Position(bunny) - center).dot(normal)), 1e-12);
      ASSERT_EQ(p.barycentric.minCoeff(), 0.0);
    }
    // A loop spans its cross-section twice, so it is longer than the smaller of the other two
    // bounding-box extents (a lower bound that holds however thin the slice is).
    const Eigen::Vector3d extent = box.diagonal();
    EXPECT_GT(loop.Length(bunny), std::min(extent[(axis + 1) % 3], extent[(axis + 2) % 3]));
    EXPECT_LT(seconds, 1.0);
  }
}

TEST_F(Bunny, ShortestPathBetweenFarVertices) {
  const Mesh& bunny = *mesh_;
  const Positions p = bunny.positions();
  Eigen::Index lowest, highest;
  p.col(0).minCoeff(&lowest);
  p.col(0).maxCoeff(&highest);
  const auto start = std::chrono::steady_clock::now();
  const SurfacePath path = ShortestSurfacePath(bunny, {int(lowest), int(highest)}, false);
  const double seconds = Seconds(start);
  const double straight = (bunny.point(lowest) - bunny.point(highest)).norm();
  std::printf("bunny shortest path %ld -> %ld: %zu points, length %.4f (straight %.4f), %.4f s\n",
              long(lowest), long(highest), path.points.size(), path.Length(bunny), straight,
              seconds);
  EXPECT_TRUE(testing::RunsAlongEdges(bunny, path));
  EXPECT_GE(path.Length(bunny), straight);
  EXPECT_LT(path.Length(bunny), 3 * straight);
  EXPECT_LT(seconds, 2.0);
}

TEST_F(Bunny, LoopCutsAPatch) {
  // A closed path around the middle of the bunny splits its faces into two sides.
  const Mesh& bunny = *mesh_;
  const Positions p = bunny.positions();
  const BoundingBox box = ComputeBoundingBox(bunny);
  // Four vertices near the middle height (y up), at the extremes of x and z.
  const double mid = (box.min.y() + box.max.y()) / 2, band = 0.02 * box.diagonal().y();
  int picks[4] = {-1, -1, -1, -1};
  for (int v = 0; v < bunny.num_vertices(); ++v) {
    if (std::abs(p(v, 1) - mid) > band) continue;
    if (picks[0] < 0 || p(v, 0) < p(picks[0], 0)) picks[0] = v;
    if (picks[1] < 0 || p(v, 2) < p(picks[1], 2)) picks[1] = v;
    if (picks[2] < 0 || p(v, 0) > p(picks[2], 0)) picks[2] = v;
    if (picks[3] < 0 || p(v, 2) > p(picks[3], 2)) picks[3] = v;
  }
  const auto start = std::chrono::steady_clock::now();
  const SurfacePath loop =
      ShortestSurfacePath(bunny, {picks[0], picks[1], picks[2], picks[3]}, true);
  Eigen::Index top, bottom;
  p.col(1).maxCoeff(&top);
  p.col(1).minCoeff(&bottom);
  const auto upper = SelectFacesInsidePath(bunny, loop, MeshPointAtVertex(bunny, int(top)).face);
  const auto lower = SelectFacesInsidePath(bunny, loop, MeshPointAtVertex(bunny, int(bottom)).face);
  const double seconds = Seconds(start);
  std::printf("bunny loop of %zu vertices: %zu + %zu of %d faces, %.4f s\n", loop.points.size(),
              upper.size(), lower.size(), bunny.num_faces(), seconds);
  EXPECT_EQ(int(upper.size() + lower.size()), bunny.num_faces());
  EXPECT_GT(upper.size(), 0.1 * bunny.num_faces());
  EXPECT_GT(lower.size(), 0.1 * bunny.num_faces());
}

}  // namespace
}  // namespace formwork
