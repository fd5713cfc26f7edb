// SPDX-License-Identifier: MIT
// Every kind of bad input gives one formwork::Error naming the file, the line and the problem.
#include <gtest/gtest.h>

#include "formwork/mesh_io.h"
#include "test_files.h"

namespace formwork {
namespace {

using testing::TemporaryFolder;

struct BadFile {
  std::string name;
  std::string contents;
  std::string expected;  ///< a fragment of the message, including "file:line" where known
};

class BadMeshFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadMeshFile, FailsWithLocatedOneLineMessage) {
  TemporaryFolder folder;
  const BadFile& bad = GetParam();
  const std::string path = folder.Write(bad.name, bad.contents);
  try {
    ReadMesh(path);
    FAIL() << "no error for " << bad.name;
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(bad.expected), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

std::string Garbage() {
  std::string bytes;
  unsigned state = 12345;
  for (int i = 0; i < 3000; ++i) {
    state = state * 1103515245u + 12345u;
    bytes.push_back(static_cast<char>(state >> 16));
  }
  return bytes;
}

const char* kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadMeshFile,
    ::testing::Values(
        BadFile{"empty.off", "", "empty.off: the file is empty"},
        BadFile{"blank.obj", "\n\n  \n", "the file is empty"},
        BadFile{"truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n",
                "truncated.off:4: truncated: the header declares 4 vertices, the file ends after 2"},
        BadFile{"truncated_faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                "truncated: the header declares 2 faces, the file ends after 1"},
        BadFile{"garbage.off", Garbage(), "garbage.off:1: not an OFF file"},
        BadFile{"garbage.ply", Garbage(), "not a PLY file"},
        BadFile{"garbage.stl", Garbage(), "not an STL file"},
        BadFile{"garbage.obj", Garbage(), "not a text OBJ file"},
        BadFile{"mesh.xyz", "OFF\n", "unsupported file extension '.xyz'"},
        BadFile{"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n",
                "nan.off:4: vertex 1 x coordinate is not finite: 'nan'"},
        BadFile{"inf.obj", "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n",
                "inf.obj:3: vertex 2 y coordinate is not finite: '-inf'"},
        BadFile{"nan.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 0 NaN\n3 0 1 2\n",
                "nan.ply:12: vertex 2 z coordinate is not finite"},
        BadFile{"text.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n",
                "text.off:4: vertex 1 y coordinate is not a number: 'zero'"},
        BadFile{"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n",
                "range.off:6: face 0 references vertex 5, but the file has 3 vertices"},
        BadFile{"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
                "negative.off:6: face 0 references vertex -1"},
        BadFile{"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
                "range.obj:4: face 0 references vertex 4, but the file has 3 vertices (indices 1 to 3)"},
        BadFile{"range.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                "range.ply:13: face 0 references vertex 3"},
        BadFile{"zero_area.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n2 0 0\n3 0 1 2\n3 0 3 1\n",
                "zero_area.off:8: face 1 (0 3 1) has zero area"},
        BadFile{"non_manifold.off",
                "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 4 1\n",
                "non_manifold.off:10: face 2 (0 4 1) makes an edge non-manifold"},
        BadFile{"isolated.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n5 5 5\n3 0 1 2\n",
                "isolated.off:6: vertex 3 is isolated"},
        BadFile{"duplicate.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 2 3 1\n",
                "duplicate.obj:5: face 1 (1 2 0) duplicates an earlier face"},
        BadFile{"truncated.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n",
                "truncated.stl:5: truncated: the file ends inside triangle 0"},
        BadFile{"no_header_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n",
                "truncated: the PLY header has no 'end_header'"}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string name = info.param.name;
      for (char& c : name) if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

TEST(MeshIoErrors, MissingFileAndDirectory) {
  EXPECT_FORMWORK_ERROR(ReadMesh("/nonexistent/mesh.off"), "/nonexistent/mesh.off: no such file");
  TemporaryFolder folder;
  EXPECT_FORMWORK_ERROR(ReadMesh(folder.path()), "unsupported file extension");
}

TEST(MeshIoErrors, TruncatedBinaryStl) {
  TemporaryFolder folder;
  std::string bytes(80, ' ');
  const std::uint32_t count = 10;
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  bytes.append(50 * 9, '\0');  // one triangle short
  const std::string path = folder.Write("short.stl", bytes);
  EXPECT_FORMWORK_ERROR(ReadMesh(path), "truncated: a binary STL file with the 10 triangles");
}

TEST(MeshIoErrors, LenientReadKeepsWhatAManifoldMeshCanHold) {
  TemporaryFolder folder;
  const std::string path = folder.Write("defects.off",
      "OFF\n6 4 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n9 9 9\n3 0 1 2\n3 1 0 3\n3 0 4 1\n3 2 0 1\n");
  MeshReadOptions lenient;
  lenient.refuse_defects = false;
  const Mesh mesh = ReadMesh(path, lenient);
  EXPECT_EQ(mesh.num_vertices(), 6);  // the isolated vertex is kept
  EXPECT_EQ(mesh.num_faces(), 2);     // the non-manifold and the duplicate face are dropped
}

}  // namespace
}  // namespace formwork
