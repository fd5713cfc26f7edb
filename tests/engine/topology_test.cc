// SPDX-License-Identifier: MIT
// Genus, boundary loops and components on shapes whose topology is known.
#include "formwork/topology.h"

#include <gtest/gtest.h>

#include "formwork/generators.h"

namespace formwork {
namespace {

TEST(Topology, ClosedShapes) {
  EXPECT_EQ(Genus(MakeIcosphere(1.0, 2)), 0);
  EXPECT_EQ(Genus(MakeUvSphere(1.0, 8, 12)), 0);
  EXPECT_EQ(Genus(MakeTorus(2.0, 0.5, 16, 8)), 1);
  EXPECT_TRUE(BoundaryLoops(MakeTorus(2.0, 0.5, 16, 8)).empty());
}

TEST(Topology, CylinderHasTwoBoundaryLoops) {
  const Mesh cylinder = MakeCylinder(1.0, 2.0, 5, 16);
  const auto loops = BoundaryLoops(cylinder);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].size(), 16u);
  EXPECT_EQ(loops[1].size(), 16u);
  EXPECT_EQ(Genus(cylinder), 0);
}

TEST(Topology, DiskHasOneBoundaryLoopAroundItsRim) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 4, 3);
  const auto loops = BoundaryLoops(grid);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 14u);  // 2 * (4 + 3)
  EXPECT_EQ(Genus(grid), 0);
  EXPECT_EQ(ConnectedComponents(grid), 1);
}

TEST(Topology, ComponentsAddUpAndGenusSums) {
  const Mesh a = MakeTorus(2.0, 0.5, 12, 6);
  const Mesh b = MakeTorus(2.0, 0.5, 12, 6);
  Positions p(a.num_vertices() + b.num_vertices(), 3);
  p << a.positions(), (b.positions().rowwise() + Eigen::RowVector3d(10, 0, 0));
  FaceIndices f(a.num_faces() + b.num_faces(), 3);
  f << a.faces(), (b.faces().array() + a.num_vertices()).matrix();
  const Mesh two = Mesh::FromArrays(p, f);
  EXPECT_EQ(ConnectedComponents(two), 2);
  EXPECT_EQ(Genus(two), 2);
}

TEST(Topology, EmptyMeshHasUndefinedGenus) { EXPECT_EQ(Genus(Mesh()), -1); }

}  // namespace
}  // namespace formwork
