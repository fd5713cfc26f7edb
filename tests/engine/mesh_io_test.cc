// SPDX-License-Identifier: MIT
// Reading and writing OFF, OBJ, PLY and STL: round trips, precision, STL soups, attributes,
// comments and blank lines, atomic writes that never overwrite by accident.
#include "formwork/mesh_io.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "formwork/generators.h"
#include "formwork/geometry.h"
#include "test_files.h"

namespace formwork {
namespace {

using testing::TemporaryFolder;

class MeshRoundTrip : public ::testing::TestWithParam<std::pair<std::string, bool>> {};

TEST_P(MeshRoundTrip, KeepsConnectivityAndPositions) {
  const auto [extension, binary] = GetParam();
  TemporaryFolder folder;
  const Mesh torus = MakeTorus(2.0, 0.7, 24, 12);
  const std::string path = folder.File("torus" + extension);
  MeshWriteOptions options;
  options.binary = binary;
  WriteMesh(torus, path, options);
  const Mesh back = ReadMesh(path);
  ASSERT_EQ(back.num_vertices(), torus.num_vertices());
  ASSERT_EQ(back.num_faces(), torus.num_faces());
  EXPECT_NEAR(SurfaceArea(back), SurfaceArea(torus), 1e-5);
  if (extension != ".stl") {
    // OFF, OBJ and PLY keep double precision: the positions come back bit for bit.
    EXPECT_EQ(back.positions(), torus.positions());
    EXPECT_EQ(back.faces(), torus.faces());
  } else {
    // STL holds float32 (by specification) and re-numbers vertices by first appearance:
    // compare each vertex with its original, to float32's 6e-8 relative at radius 2.7.
    const double tolerance = 3e-7 * 2.7;
    const Positions original = torus.positions(), read = back.positions();
    for (int v = 0; v < read.rows(); ++v) {
      const double nearest = (original.rowwise() - read.row(v)).rowwise().norm().minCoeff();
      EXPECT_LT(nearest, tolerance) << "vertex " << v;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllFormats, MeshRoundTrip,
                         ::testing::Values(std::make_pair(".off", false), std::make_pair(".obj", false),
                                           std::make_pair(".ply", false), std::make_pair(".ply", true),
                                           std::make_pair(".stl", false), std::make_pair(".stl", true)));

TEST(MeshIo, MergesStlTriangleSoupByPosition) {
  TemporaryFolder folder;
  // Two triangles of a square, each listing its own copies of the shared corners.
  const std::string path = folder.Write("soup.stl",
      "solid square\n"
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 1 1 0\n endloop\nendfacet\n"
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 1 0\n  vertex 0 1 0\n endloop\nendfacet\n"
      "endsolid square\n");
  const Mesh mesh = ReadMesh(path);
  EXPECT_EQ(mesh.num_vertices(), 4);
  EXPECT_EQ(mesh.num_faces(), 2);
  EXPECT_EQ(mesh.num_edges(), 5);
}

TEST(MeshIo, ReadsCommentsBlankLinesAndPolygons) {
  TemporaryFolder folder;
  const std::string path = folder.Write("quad.off",
      "# a comment before the header\nOFF\n# counts follow\n4 1 0\n\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n\n\n");
  const RawMesh raw = ReadRawMesh(path);
  EXPECT_EQ(raw.faces.rows(), 2);  // the quad is fan-triangulated
  EXPECT_EQ(raw.vertex_lines, (std::vector<int>{6, 7, 8, 9}));
  EXPECT_EQ(raw.face_lines, (std::vector<int>{10, 10}));
  EXPECT_NEAR(SurfaceArea(ReadMesh(path)), 1.0, 1e-15);
}

TEST(MeshIo, ReadsObjWithSlashesAndNegativeIndices) {
  TemporaryFolder folder;
  const std::string path = folder.Write("tri.obj",
      "# obj\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nv 1 1 0\nf -3 -1 -2\n");
  const Mesh mesh = ReadMesh(path);
  EXPECT_EQ(mesh.num_vertices(), 4);
  EXPECT_EQ(mesh.num_faces(), 2);
}

TEST(MeshIo, KeepsFullDoublePrecisionInText) {
  TemporaryFolder folder;
  const std::string path = folder.Write("precise.off",
      "OFF\n3 1 0\n0.12345678901234567 0 0\n1 0 0\n0 1 1e-9\n3 0 1 2\n");
  const Mesh mesh = ReadMesh(path);
  EXPECT_EQ(mesh.point(0).x(), 0.12345678901234567);
  EXPECT_EQ(mesh.point(2).z(), 1e-9);
}

// Coordinates no float32 holds: thirds, values that differ in the 16th digit, a large offset
// with a small detail, and magnitudes from 1e-20 to 3e20 (within float32's range, where
// OpenMesh's own parse of the same file does not fail).
Mesh MeshNeedingDoubles() {
  Positions x(5, 3);
  x << 1.0 / 3.0, 2.0 / 3.0, -1.0 / 7.0,
       0.1 + 1e-15, 0.1, 0.1 - 2e-16,
       12345.678901234567, -9876.5432109876543, 1.0000000000000002e-20,
       3.0000000000000004e20, -1e-16, 0.7071067811865476,
       M_PI, -M_E, 1.0 + 2.220446049250313e-16;
  FaceIndices f(3, 3);
  f << 0, 1, 2, 0, 2, 3, 0, 3, 4;
  return Mesh::FromArrays(x, f, "doubles");
}

class MeshDoublePrecision : public ::testing::TestWithParam<std::pair<std::string, bool>> {};

TEST_P(MeshDoublePrecision, WritesAndReadsCoordinatesBitForBit) {
  const auto [extension, binary] = GetParam();
  TemporaryFolder folder;
  Mesh mesh = MeshNeedingDoubles();
  mesh.SetVertexAttribute("kappa1", (Eigen::VectorXd(5) << 1.0 / 3.0, -1e-17, 2.5, 1e20, -0.1).finished());
  const std::string path = folder.File("doubles" + extension);
  MeshWriteOptions options;
  options.binary = binary;
  WriteMesh(mesh, path, options);
  const RawMesh back = ReadRawMesh(path);
  const Positions expected = mesh.positions();
  ASSERT_EQ(back.positions.rows(), expected.rows());
  for (Eigen::Index v = 0; v < expected.rows(); ++v) {
    for (int c = 0; c < 3; ++c) {
      // Bit for bit, including the subnormals; EXPECT_EQ on doubles is exact.
      EXPECT_EQ(back.positions(v, c), expected(v, c)) << extension << " vertex " << v << " coordinate " << c;
    }
  }
  EXPECT_EQ(back.faces, mesh.faces());
}

INSTANTIATE_TEST_SUITE_P(ExactFormats, MeshDoublePrecision,
                         ::testing::Values(std::make_pair(".off", false), std::make_pair(".obj", false),
                                           std::make_pair(".ply", false), std::make_pair(".ply", true)));

TEST(MeshIo, BinaryPlyDeclaresDoubleCoordinates) {
  TemporaryFolder folder;
  const std::string path = folder.File("sphere.ply");
  MeshWriteOptions options;
  options.binary = true;
  WriteMesh(MakeIcosphere(1.0, 1), path, options);
  std::ifstream stream(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  const std::string header = text.substr(0, text.find("end_header"));
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos) << header;
  EXPECT_NE(header.find("property double x"), std::string::npos) << header;
  // 42 vertices of three doubles, 80 faces of one count byte and three int32.
  EXPECT_EQ(text.size() - (text.find("end_header") + 11), 42u * 24 + 80u * 13);
  const Mesh back = ReadMesh(path);
  EXPECT_EQ(back.positions(), MakeIcosphere(1.0, 1).positions());
}

TEST(MeshIo, StlStaysSinglePrecision) {
  // Documented in mesh_io.h: STL is float32, so a coordinate that needs a double is rounded to
  // the nearest float32.
  TemporaryFolder folder;
  Positions x(3, 3);
  x << 0.1, 0.1, 0.1, 1.1, 0.1, 0.1, 0.1, 1.1, 0.1;
  const std::string path = folder.File("triangle.stl");
  WriteMesh(Mesh::FromArrays(x, (FaceIndices(1, 3) << 0, 1, 2).finished()), path);
  const Mesh back = ReadMesh(path);
  ASSERT_EQ(back.num_vertices(), 3);
  EXPECT_NE(back.point(0).x(), 0.1);
  EXPECT_EQ(back.point(0).x(), static_cast<double>(0.1f));
}

TEST(MeshIo, WritesPlyAttributes) {
  TemporaryFolder folder;
  Mesh mesh = MakeIcosphere(1.0, 1);
  mesh.SetVertexAttribute("kappa1", Eigen::VectorXd::Constant(mesh.num_vertices(), 1.0));
  mesh.SetFaceAttribute("panel", Eigen::VectorXd::LinSpaced(mesh.num_faces(), 0, mesh.num_faces() - 1));
  const std::string path = folder.File("sphere.ply");
  WriteMesh(mesh, path);
  std::ifstream stream(path);
  const std::string text((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  const std::string header = text.substr(0, text.find("end_header"));
  EXPECT_NE(header.find("property double kappa1"), std::string::npos) << header;
  EXPECT_NE(header.find("property double panel"), std::string::npos) << header;
  EXPECT_EQ(ReadMesh(path).num_vertices(), mesh.num_vertices());
}

TEST(MeshIo, RefusesToOverwriteUnlessAllowed) {
  TemporaryFolder folder;
  const Mesh mesh = MakeIcosphere(1.0, 0);
  const std::string path = folder.File("out.off");
  WriteMesh(mesh, path);
  const auto size_before = std::filesystem::file_size(path);
  EXPECT_FORMWORK_ERROR(WriteMesh(MakeIcosphere(1.0, 2), path), "refusing to overwrite");
  EXPECT_EQ(std::filesystem::file_size(path), size_before);
  MeshWriteOptions overwrite;
  overwrite.allow_overwrite = true;
  WriteMesh(MakeIcosphere(1.0, 2), path, overwrite);
  EXPECT_EQ(ReadMesh(path).num_vertices(), 162);
}

TEST(MeshIo, LeavesNoTemporaryFilesBehind) {
  TemporaryFolder folder;
  WriteMesh(MakeIcosphere(1.0, 1), folder.File("a.ply"));
  WriteMesh(MakeIcosphere(1.0, 1), folder.File("b.stl"));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder.path())) {
    EXPECT_EQ(entry.path().filename().string().rfind(".", 0), std::string::npos) << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 2);
}

TEST(MeshIo, WriteFailsClearlyIntoMissingFolder) {
  EXPECT_FORMWORK_ERROR(WriteMesh(MakeIcosphere(1.0, 0), "/nonexistent-folder/x.off"),
                        "does not exist");
}

TEST(MeshIo, ChoosesFormatByExtensionCaseInsensitively) {
  EXPECT_EQ(MeshFormatFromPath("a/B.OFF"), MeshFormat::kOff);
  EXPECT_EQ(MeshFormatFromPath("x.Ply"), MeshFormat::kPly);
  EXPECT_FORMWORK_ERROR(MeshFormatFromPath("mesh.vtk"), "unsupported file extension '.vtk'");
  EXPECT_FORMWORK_ERROR(MeshFormatFromPath("mesh"), "unsupported file extension '(none)'");
}

}  // namespace
}  // namespace formwork
