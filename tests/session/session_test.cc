// SPDX-License-Identifier: MIT
#include "formwork/session.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "formwork/generators.h"
#include "formwork/mesh_io.h"
#include "test_files.h"

namespace formwork {
namespace {

using formwork::testing::TemporaryFolder;

std::string ReadText(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

// Doubles that a decimal writer with too few digits, or one that prints "-0" as "0", would
// change: the session must bring back exactly the same bits.
TEST(Session, FieldsAndPositionsRoundTripBitForBit) {
  TemporaryFolder folder;
  Session session = NewSession(folder.File("m.off"));
  const double values[] = {0.1, 1.0 / 3.0, -0.0, 1e-310, 1.7976931348623157e308, 2.0 / 3.0 * 1e-7, 12345.678901234567};
  SessionField field;
  field.values = Eigen::Map<const Eigen::VectorXd>(values, std::size(values));
  session.fields["adaptive_weights"] = field;
  SessionResult result;
  result.positions.resize(3, 3);
  result.positions << std::nextafter(1.0, 2.0), -1e-300, 3.141592653589793, 0.1 + 0.2, 7, -0.0, 1e22, 5e-324, 1.0 / 7.0;
  result.report = {{"converged", true}, {"final_cost", 0.30000000000000004}};
  session.result = result;
  session.view = {{"map", "kappa1"}};
  session.setup = {{"weights", {{"conformal", 1.0}}}};
  WriteSession(session, folder.File("s.json"));

  const Session loaded = ReadSession(folder.File("s.json"));
  EXPECT_EQ(loaded.kind, SessionKind::kMesh);
  EXPECT_EQ(loaded.source, session.source);
  ASSERT_EQ(loaded.fields.count("adaptive_weights"), 1u);
  const Eigen::VectorXd& back = loaded.fields.at("adaptive_weights").values;
  ASSERT_EQ(back.size(), field.values.size());
  for (Eigen::Index i = 0; i < back.size(); ++i) {
    EXPECT_EQ(std::signbit(back[i]), std::signbit(field.values[i])) << i;
    EXPECT_EQ(back[i], field.values[i]) << i;
  }
  ASSERT_TRUE(loaded.result.has_value());
  ASSERT_EQ(loaded.result->positions.rows(), 3);
  for (Eigen::Index i = 0; i < 9; ++i) {
    EXPECT_EQ(loaded.result->positions.data()[i], result.positions.data()[i]) << i;
    EXPECT_EQ(std::signbit(loaded.result->positions.data()[i]), std::signbit(result.positions.data()[i])) << i;
  }
  EXPECT_EQ(loaded.result->report, result.report);
  EXPECT_EQ(loaded.view, session.view);
  EXPECT_EQ(loaded.setup, session.setup);
  // Writing what was read gives the same bytes.
  WriteSession(loaded, folder.File("again.json"));
  EXPECT_EQ(ReadText(folder.File("again.json")), ReadText(folder.File("s.json")));
}

TEST(Session, SourceIsRelativeToTheSessionFile) {
  TemporaryFolder folder;
  std::filesystem::create_directories(folder.File("meshes"));
  std::filesystem::create_directories(folder.File("sessions"));
  Session session = NewSession(folder.File("meshes/m.off"));
  WriteSession(session, folder.File("sessions/s.json"));
  EXPECT_NE(ReadText(folder.File("sessions/s.json")).find("\"source\": \"../meshes/m.off\""), std::string::npos);
  EXPECT_EQ(ReadSession(folder.File("sessions/s.json")).source, session.source);
}

TEST(Session, KindFromTheExtension) {
  EXPECT_EQ(SessionKindFromSource("a/b.PLY"), SessionKind::kMesh);
  EXPECT_EQ(SessionKindFromSource("photo.jpeg"), SessionKind::kImage);
  EXPECT_EQ(SessionKindFromSource("roof.json"), SessionKind::kPaneling);
  EXPECT_FORMWORK_ERROR(SessionKindFromSource("notes.txt"), "notes.txt: cannot tell what to open from the extension '.txt'");
  EXPECT_FORMWORK_ERROR(NewSession(""), "the source path is empty");
}

TEST(Session, RefusesNewerVersionsAndBadFiles) {
  TemporaryFolder folder;
  const std::string newer = folder.Write(
      "newer.json", R"({"format": "formwork.session", "version": 7, "kind": "mesh", "source": "m.off", "hologram": 1})");
  EXPECT_FORMWORK_ERROR(ReadSession(newer), "newer.json: session format version 7 was written by a newer Formwork");
  const std::string foreign = folder.Write("foreign.json", R"({"weights": {"conformal": 1}})");
  EXPECT_FORMWORK_ERROR(ReadSession(foreign), "foreign.json: not a session file");
  const std::string key = folder.Write(
      "key.json", R"({"format": "formwork.session", "version": 1, "kind": "mesh", "source": "m.off", "colour": 1})");
  EXPECT_FORMWORK_ERROR(ReadSession(key), "key.json: unknown key 'colour'");
  const std::string kind = folder.Write(
      "kind.json", R"({"format": "formwork.session", "version": 1, "kind": "video", "source": "m.off"})");
  EXPECT_FORMWORK_ERROR(ReadSession(kind), "unknown session kind 'video'");
  const std::string field = folder.Write(
      "field.json",
      R"({"format": "formwork.session", "version": 1, "kind": "mesh", "source": "m.off",
          "fields": {"w": {"values": [1, "two"]}}})");
  EXPECT_FORMWORK_ERROR(ReadSession(field), "field.json: fields.w.values[1]: expected a number, got \"two\"");
  const std::string rows = folder.Write(
      "rows.json",
      R"({"format": "formwork.session", "version": 1, "kind": "mesh", "source": "m.off", "source_vertices": 2,
          "result": {"positions": [[0, 0, 0]], "report": {}}})");
  EXPECT_FORMWORK_ERROR(ReadSession(rows), "rows.json: result.positions: has 1 rows, but the source mesh has 2 vertices");
  const std::string version = folder.Write("version.json", R"({"format": "formwork.session", "version": "1"})");
  EXPECT_FORMWORK_ERROR(ReadSession(version), "version.json: version: expected an integer");
}

TEST(Session, WritingRefusesNonFiniteValuesAndItsOwnSource) {
  TemporaryFolder folder;
  Session session = NewSession(folder.File("m.off"));
  EXPECT_FORMWORK_ERROR(WriteSession(session, folder.File("m.off")), "is the session's own source");
  SessionField field;
  field.values = Eigen::VectorXd::Constant(3, 1.0);
  field.values[2] = std::numeric_limits<double>::quiet_NaN();
  session.fields["w"] = field;
  EXPECT_FORMWORK_ERROR(WriteSession(session, folder.File("s.json")), "field 'w' holds a non-finite value (entry 2)");
  EXPECT_FALSE(std::filesystem::exists(folder.File("s.json")));
}

TEST(Session, CheckSessionMeshRecordsAndComparesCounts) {
  TemporaryFolder folder;
  const Mesh mesh = MakeIcosphere(1.0, 1);
  Session session = NewSession(folder.File("m.off"));
  CheckSessionMesh(session, mesh, "s.json");
  EXPECT_EQ(session.source_vertices, mesh.num_vertices());
  EXPECT_EQ(session.source_faces, mesh.num_faces());
  SessionField field;
  field.values = Eigen::VectorXd::Ones(5);
  session.fields["adaptive_weights"] = field;
  EXPECT_FORMWORK_ERROR(CheckSessionMesh(session, mesh, "s.json"),
                        "s.json: field 'adaptive_weights' has 5 values, but the mesh has 42 vertices");
  session.fields.clear();
  EXPECT_FORMWORK_ERROR(CheckSessionMesh(session, MakeIcosphere(1.0, 2), "s.json"),
                        "the session was saved with a 42-vertex, 80-face mesh");
}

TEST(Session, ReadSessionMeshShowsTheResult) {
  TemporaryFolder folder;
  const Mesh mesh = MakeIcosphere(1.0, 1);
  WriteMesh(mesh, folder.File("m.off"));
  Session session = NewSession(folder.File("m.off"));
  WriteSession(session, folder.File("m.session.json"));
  const Mesh source = ReadSessionMesh(folder.File("m.session.json"));
  EXPECT_EQ(source.num_vertices(), mesh.num_vertices());
  EXPECT_TRUE(source.positions().isApprox(mesh.positions(), 1e-6));

  SessionResult result;
  result.positions = 2.0 * mesh.positions();
  session.result = result;
  WriteSession(session, folder.File("m.session.json"));
  EXPECT_EQ(ReadSessionMesh(folder.File("m.session.json")).positions(), result.positions);

  Session design = NewSession(folder.File("roof.json"));
  WriteSession(design, folder.File("roof.session.json"));
  EXPECT_FORMWORK_ERROR(ReadSessionMesh(folder.File("roof.session.json")),
                        "roof.session.json: this is a 'paneling' session; only mesh sessions can be shown");
  EXPECT_TRUE(IsSessionFileName("a/b/Fandisk.Session.JSON"));
  EXPECT_FALSE(IsSessionFileName("a/b/fandisk.json"));
  EXPECT_FALSE(IsSessionFileName(".session.json"));
}

}  // namespace
}  // namespace formwork
