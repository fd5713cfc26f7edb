// SPDX-License-Identifier: MIT
// The real meshes from Debian's libcgal-demo read cleanly with the expected topology.
#include <filesystem>

#include <gtest/gtest.h>

#include "formwork/geometry.h"
#include "formwork/mesh_info.h"
#include "formwork/mesh_io.h"
#include "formwork/topology.h"
#include "test_files.h"

namespace formwork {
namespace {

TEST(RealMeshes, FandiskIsClosedGenusZero) {
  const std::string path = testing::RealMesh("fandisk.off");
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " (install libcgal-demo: scripts/setup.sh)";
  const Mesh mesh = ReadMesh(path);
  EXPECT_EQ(mesh.num_vertices(), 6475);
  EXPECT_EQ(Genus(mesh), 0);
  EXPECT_TRUE(BoundaryLoops(mesh).empty());
  const MeshInfo info = InspectMeshFile(path);
  EXPECT_EQ(info.ToJson()["vertices"], 6475);
  EXPECT_EQ(info.ToJson()["genus"], 0);
  EXPECT_TRUE(info.defect_messages.empty());
}

TEST(RealMeshes, BunnyIsClosedGenusZero) {
  const Mesh mesh = ReadMesh(testing::RealMesh("bunny00.off"));
  EXPECT_EQ(mesh.num_vertices(), 37706);
  EXPECT_EQ(Genus(mesh), 0);
  EXPECT_GT(FaceAreas(mesh).minCoeff(), 0.0);
}

TEST(RealMeshes, OpenMeshesHaveBoundaries) {
  for (const char* name : {"mesh_with_border.off", "plane.off", "cylinder.off"}) {
    const std::string path = testing::RealMesh(name);
    if (!std::filesystem::exists(path)) continue;
    const MeshInfo info = InspectMeshFile(path);
    EXPECT_GE(info.boundary_loops, 1) << name;
    EXPECT_GE(info.genus, 0) << name;
  }
}

}  // namespace
}  // namespace formwork
