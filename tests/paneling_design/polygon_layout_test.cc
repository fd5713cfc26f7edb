// SPDX-License-Identifier: MIT
// ReadPolygonLayout: polygons kept as they are in the file (no triangulation), T-junction
// vertices kept in the loops that list them, and every bad input reported with file and line.
#include <gtest/gtest.h>

#include "formwork/error.h"
#include "formwork/paneling_design.h"
#include "test_files.h"

namespace formwork {
namespace {

using testing::TemporaryFolder;

// A 2 x 2 grid of quads on z = x y / 10, as scripts/make_panel_design.py writes layouts.
const char* kQuadGrid =
    "# layout\n"
    "v 0 0 0\nv 1 0 0\nv 2 0 0\n"
    "v 0 1 0\nv 1 1 0.1\nv 2 1 0.2\n"
    "v 0 2 0\nv 1 2 0.2\nv 2 2 0.4\n"
    "f 1 2 5 4\nf 2 3 6 5\nf 4 5 8 7\nf 5 6 9 8\n";

TEST(PolygonLayout, ReadsQuadsAsPolygons) {
  TemporaryFolder folder;
  const std::string path = folder.Write("grid.obj", kQuadGrid);
  const PolygonLayout layout = ReadPolygonLayout(path);
  EXPECT_EQ(layout.path, path);
  ASSERT_EQ(layout.positions.rows(), 9);
  ASSERT_EQ(layout.faces.size(), 4u);
  EXPECT_EQ(layout.faces[0], (std::vector<int>{0, 1, 4, 3}));
  EXPECT_EQ(layout.faces[3], (std::vector<int>{4, 5, 8, 7}));
  EXPECT_EQ(layout.face_lines, (std::vector<int>{11, 12, 13, 14}));  // after a comment and 9 vertices
  EXPECT_DOUBLE_EQ(layout.positions(8, 2), 0.4);
}

TEST(PolygonLayout, KeepsFullDoublePrecision) {
  TemporaryFolder folder;
  const std::string path = folder.Write(
      "precise.obj", "v 0.123456789012345 0 0\nv 1 0 0\nv 1 1 1000.000000123\nf 1 2 3\n");
  const PolygonLayout layout = ReadPolygonLayout(path);
  EXPECT_EQ(layout.positions(0, 0), 0.123456789012345);
  EXPECT_EQ(layout.positions(2, 2), 1000.000000123);
}

// Two quads sit on the top edge of a wider bottom face; the bottom face lists the middle vertex
// of its top edge (a T-junction) and so is a pentagon.
//   5---6---7
//   |   |   |
//   4---3---2
//   |       |
//   0-------1
const char* kPentagonWithTJunction =
    "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 0 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\n"
    "f 1 2 3 4 5\n"
    "f 5 4 7 6\n"
    "f 4 3 8 7\n";

TEST(PolygonLayout, KeepsPentagonWithTJunction) {
  TemporaryFolder folder;
  const PolygonLayout layout = ReadPolygonLayout(folder.Write("t.obj", kPentagonWithTJunction));
  ASSERT_EQ(layout.faces.size(), 3u);
  EXPECT_EQ(layout.faces[0], (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(layout.faces[1], (std::vector<int>{4, 3, 6, 5}));
  EXPECT_EQ(layout.faces[2], (std::vector<int>{3, 2, 7, 6}));
}

TEST(PolygonLayout, ReadsOffPolygons) {
  TemporaryFolder folder;
  const std::string path = folder.Write(
      "t.off",
      "OFF\n# a comment\n8 3 0\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n0 1 0\n0 2 0\n1 2 0\n2 2 0\n"
      "5 0 1 2 3 4\n4 4 3 6 5\n4 3 2 7 6\n");
  const PolygonLayout layout = ReadPolygonLayout(path);
  ASSERT_EQ(layout.faces.size(), 3u);
  EXPECT_EQ(layout.faces[0].size(), 5u);
  EXPECT_EQ(layout.faces[2], (std::vector<int>{3, 2, 7, 6}));
}

TEST(PolygonLayout, ReadsPlyPolygons) {
  TemporaryFolder folder;
  const std::string path = folder.Write(
      "t.ply",
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
      "property double z\nelement face 3\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n2 0 0\n2 1 0\n1 1 0\n0 1 0\n0 2 0\n1 2 0\n2 2 0\n"
      "5 0 1 2 3 4\n4 4 3 6 5\n4 3 2 7 6\n");
  const PolygonLayout layout = ReadPolygonLayout(path);
  ASSERT_EQ(layout.faces.size(), 3u);
  EXPECT_EQ(layout.faces[0], (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(layout.positions(7, 1), 2.0);
}

TEST(PolygonLayout, RefusesMissingFile) {
  TemporaryFolder folder;
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(folder.File("none.obj")), "none.obj: no such file");
}

TEST(PolygonLayout, RefusesNonFiniteCoordinate) {
  TemporaryFolder folder;
  const std::string path = folder.Write("nan.obj", "v 0 0 0\nv 1 0 nan\nv 1 1 0\nf 1 2 3\n");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(path), "nan.obj:2: ");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(path), "not finite");
  const std::string inf = folder.Write("inf.obj", "v 0 0 0\nv 1 0 0\nv 1 1 inf\nf 1 2 3\n");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(inf), "inf.obj:3: ");
}

TEST(PolygonLayout, RefusesFaceWithTwoDistinctVertices) {
  TemporaryFolder folder;
  const std::string path =
      folder.Write("two.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 1 2 1\n");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(path), "two.obj:5: face 1 has 2 distinct vertices");
}

TEST(PolygonLayout, RefusesFaceWithTwoVertices) {
  TemporaryFolder folder;
  const std::string path = folder.Write("short.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 1 2\n");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(path), "short.obj:5: ");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(path), "at least 3");
}

TEST(PolygonLayout, RefusesRepeatedVertexInLoop) {
  TemporaryFolder folder;
  const std::string path =
      folder.Write("repeat.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 2 3 4\n");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(path), "repeat.obj:5: face 0 repeats a vertex");
}

TEST(PolygonLayout, RefusesOutOfRangeIndex) {
  TemporaryFolder folder;
  const std::string path = folder.Write("range.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(path), "range.obj:4: ");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(path), "vertex");
}

TEST(PolygonLayout, RefusesNoFaces) {
  TemporaryFolder folder;
  const std::string path = folder.Write("points.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\n");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(path), "points.obj: the layout has no faces");
}

TEST(PolygonLayout, RefusesStl) {
  TemporaryFolder folder;
  const std::string path = folder.Write("soup.stl", "solid x\nendsolid x\n");
  EXPECT_FORMWORK_ERROR(ReadPolygonLayout(path), "not STL");
}

}  // namespace
}  // namespace formwork
