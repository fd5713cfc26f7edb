// SPDX-License-Identifier: MIT
#include "formwork/session.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "formwork/atomic_file.h"
#include "formwork/error.h"
#include "formwork/mesh_io.h"
#include "json_entry.h"

namespace formwork {
namespace {

namespace fs = std::filesystem;
using json_entry::Entry;
using json_entry::Json;

// The value of "format": tells a session file from the other JSON files of the project
// (constraints, designs, reports) that a user might open by mistake.
constexpr const char* kFormatTag = "formwork.session";

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string AbsoluteNormal(const std::string& path) {
  std::error_code error;
  fs::path absolute = fs::absolute(fs::path(path), error);
  if (error) absolute = fs::path(path);
  return absolute.lexically_normal().string();
}

// Reads `count` finite numbers from the array `entry` (one line per failure: the index and
// the value, never the whole array).
Eigen::VectorXd FiniteNumbers(const Entry& entry) {
  if (!entry.value().is_array()) entry.Fail("expected a list of numbers");
  const Json& array = entry.value();
  Eigen::VectorXd values(static_cast<Eigen::Index>(array.size()));
  for (size_t i = 0; i < array.size(); ++i) {
    const Json& item = array[i];
    if (!item.is_number()) entry.Element(i).Fail(fmt::format("expected a number, got {}", item.dump()));
    values[static_cast<Eigen::Index>(i)] = item.get<double>();
  }
  return values;
}

Positions ReadPositions(const Entry& entry) {
  if (!entry.value().is_array()) entry.Fail("expected a list of [x, y, z] rows");
  const Json& rows = entry.value();
  Positions positions(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) {
    const Entry row = entry.Element(i);
    if (!row.value().is_array() || row.value().size() != 3) row.Fail("expected [x, y, z]");
    for (size_t k = 0; k < 3; ++k) {
      const double v = row.Element(k).Number();
      if (!std::isfinite(v)) row.Element(k).Fail("not a finite number");
      positions(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = v;
    }
  }
  return positions;
}

// nlohmann writes doubles with the shortest digits that parse back to the same double, so a
// written session reads back bit for bit; it would write NaN as null, hence the checks.
void RequireFinite(const Eigen::Ref<const Eigen::MatrixXd>& values, const std::string& path,
                   const std::string& what) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values.data()[i])) {
      throw Error(path, fmt::format("{} holds a non-finite value (entry {}); not saved", what, i));
    }
  }
}

// A nested document dumped with two-space indentation, shifted right by `indent` spaces so it
// nests in the hand-laid-out top level.
std::string Indented(const Json& value, int indent) {
  std::string text = value.dump(2);
  std::string shifted;
  shifted.reserve(text.size());
  for (char c : text) {
    shifted += c;
    if (c == '\n') shifted.append(static_cast<size_t>(indent), ' ');
  }
  return shifted;
}

std::string CompactNumbers(const Eigen::Ref<const Eigen::VectorXd>& values) {
  // Each number through nlohmann for its round-trip formatting.
  std::string text = "[";
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (i > 0) text += ", ";
    text += Json(values[i]).dump();
  }
  return text + "]";
}

}  // namespace

const char* SessionKindName(SessionKind kind) {
  switch (kind) {
    case SessionKind::kMesh: return "mesh";
    case SessionKind::kImage: return "image";
    case SessionKind::kPaneling: return "paneling";
  }
  return "mesh";
}

SessionKind ParseSessionKind(const std::string& name, const std::string& where) {
  if (name == "mesh") return SessionKind::kMesh;
  if (name == "image") return SessionKind::kImage;
  if (name == "paneling") return SessionKind::kPaneling;
  throw Error(where, fmt::format("unknown session kind '{}' (expected mesh, image or paneling)", name));
}

SessionKind SessionKindFromSource(const std::string& path) {
  const std::string extension = Lower(fs::path(path).extension().string());
  if (extension == ".off" || extension == ".obj" || extension == ".ply" || extension == ".stl") {
    return SessionKind::kMesh;
  }
  if (extension == ".png" || extension == ".jpg" || extension == ".jpeg" || extension == ".bmp" ||
      extension == ".tga") {
    return SessionKind::kImage;
  }
  if (extension == ".json") return SessionKind::kPaneling;
  throw Error(path, fmt::format("cannot tell what to open from the extension '{}' (a mesh: .off, "
                                ".obj, .ply, .stl; a photo: .png, .jpg, .jpeg, .bmp, .tga; a "
                                "paneling design: .json)",
                                extension));
}

Session NewSession(const std::string& source, std::optional<SessionKind> kind) {
  if (source.empty()) throw Error("session", "the source path is empty");
  Session session;
  session.kind = kind ? *kind : SessionKindFromSource(source);
  session.source = AbsoluteNormal(source);
  return session;
}

Session ReadSession(const std::string& path) {
  const Json document = json_entry::ReadJsonFile(path, "session file");
  const Entry root(document, path, "");
  if (!document.is_object()) root.Fail("not a session file (expected a JSON object)");
  if (!document.contains("format") || document["format"] != kFormatTag) {
    root.Fail(fmt::format("not a session file (expected \"format\": \"{}\")", kFormatTag));
  }
  const int version = root.Child("version").Integer();
  if (version > kSessionFormatVersion) {
    root.Fail(fmt::format("session format version {} was written by a newer Formwork; this one "
                          "reads versions up to {}: open it with a newer Formwork",
                          version, kSessionFormatVersion));
  }
  if (version < 1) root.Child("version").Fail(fmt::format("must be >= 1, got {}", version));
  root.RequireObject({"format", "version", "kind", "source", "source_vertices", "source_faces",
                      "setup", "fields", "result", "view"});

  Session session;
  session.kind = ParseSessionKind(root.Child("kind").String(), path + ": kind");
  const std::string source = root.Child("source").String();
  if (source.empty()) root.Child("source").Fail("the source path is empty");
  const fs::path folder = fs::path(AbsoluteNormal(path)).parent_path();
  const fs::path source_path(source);
  session.source = (source_path.is_absolute() ? source_path : folder / source_path).lexically_normal().string();
  if (root.Has("source_vertices")) session.source_vertices = root.Child("source_vertices").Integer();
  if (root.Has("source_faces")) session.source_faces = root.Child("source_faces").Integer();
  if (session.source_vertices < 0 || session.source_faces < 0) {
    root.Fail("source_vertices and source_faces must not be negative");
  }
  if (root.Has("setup")) {
    const Entry setup = root.Child("setup");
    if (!setup.value().is_object()) setup.Fail("expected an object");
    session.setup = setup.value();
  }
  if (root.Has("fields")) {
    const Entry fields = root.Child("fields");
    if (!fields.value().is_object()) fields.Fail("expected an object of named fields");
    for (const auto& [name, unused] : fields.value().items()) {
      const Entry field = fields.Child(name);
      field.RequireObject({"domain", "values"});
      SessionField parsed;
      if (field.Has("domain")) parsed.domain = field.Child("domain").String();
      if (parsed.domain != "vertex" && parsed.domain != "sample") {
        field.Child("domain").Fail(fmt::format("unknown domain '{}' (expected vertex or sample)", parsed.domain));
      }
      parsed.values = FiniteNumbers(field.Child("values"));
      for (Eigen::Index i = 0; i < parsed.values.size(); ++i) {
        if (!std::isfinite(parsed.values[i])) field.Child("values").Element(static_cast<size_t>(i)).Fail("not a finite number");
      }
      session.fields[name] = std::move(parsed);
    }
  }
  if (root.Has("result") && !document["result"].is_null()) {
    const Entry result = root.Child("result");
    result.RequireObject({"positions", "report"});
    SessionResult parsed;
    if (result.Has("positions")) parsed.positions = ReadPositions(result.Child("positions"));
    if (result.Has("report")) {
      if (!result.Child("report").value().is_object()) result.Child("report").Fail("expected an object");
      parsed.report = document["result"]["report"];
    }
    if (session.source_vertices > 0 && parsed.positions.rows() > 0 && session.kind == SessionKind::kMesh &&
        parsed.positions.rows() != session.source_vertices) {
      result.Child("positions").Fail(fmt::format("has {} rows, but the source mesh has {} vertices",
                                                 parsed.positions.rows(), session.source_vertices));
    }
    session.result = std::move(parsed);
  }
  if (root.Has("view")) {
    if (!document["view"].is_object()) root.Child("view").Fail("expected an object");
    session.view = document["view"];
  }
  return session;
}

Json SessionToJson(const Session& session, const std::string& session_folder) {
  Json document = Json::object();
  document["format"] = kFormatTag;
  document["version"] = kSessionFormatVersion;
  document["kind"] = SessionKindName(session.kind);
  const fs::path source(session.source);
  const fs::path folder = fs::path(AbsoluteNormal(session_folder.empty() ? "." : session_folder));
  fs::path relative = source.lexically_relative(folder);
  document["source"] = relative.empty() ? session.source : relative.string();
  document["source_vertices"] = session.source_vertices;
  document["source_faces"] = session.source_faces;
  document["setup"] = session.setup;
  Json fields = Json::object();
  for (const auto& [name, field] : session.fields) {
    fields[name] = {{"domain", field.domain},
                    {"values", std::vector<double>(field.values.data(), field.values.data() + field.values.size())}};
  }
  document["fields"] = fields;
  if (session.result) {
    Json positions = Json::array();
    for (Eigen::Index i = 0; i < session.result->positions.rows(); ++i) {
      positions.push_back({session.result->positions(i, 0), session.result->positions(i, 1),
                           session.result->positions(i, 2)});
    }
    document["result"] = {{"positions", positions}, {"report", session.result->report}};
  }
  document["view"] = session.view;
  return document;
}

void WriteSession(const Session& session, const std::string& path) {
  const std::string target = AbsoluteNormal(path);
  if (target == session.source) {
    throw Error(path, "is the session's own source; a session is never written over its input");
  }
  for (const auto& [name, field] : session.fields) RequireFinite(field.values, path, "field '" + name + "'");
  if (session.result) RequireFinite(session.result->positions, path, "the result's positions");

  // Laid out by hand so that a saved session stays readable and diffs well: the setup, report
  // and view indented, a field on one line, one vertex per line.
  const Json document = SessionToJson(session, fs::path(target).parent_path().string());
  std::ostringstream text;
  text << "{\n";
  text << "  \"format\": " << document["format"].dump() << ",\n";
  text << "  \"version\": " << document["version"].dump() << ",\n";
  text << "  \"kind\": " << document["kind"].dump() << ",\n";
  text << "  \"source\": " << document["source"].dump() << ",\n";
  text << "  \"source_vertices\": " << session.source_vertices << ",\n";
  text << "  \"source_faces\": " << session.source_faces << ",\n";
  text << "  \"setup\": " << Indented(session.setup, 2) << ",\n";
  text << "  \"fields\": {";
  bool first = true;
  for (const auto& [name, field] : session.fields) {
    text << (first ? "\n" : ",\n") << "    " << Json(name).dump() << ": {\"domain\": " << Json(field.domain).dump()
         << ", \"values\": " << CompactNumbers(field.values) << "}";
    first = false;
  }
  text << (first ? "},\n" : "\n  },\n");
  if (session.result) {
    text << "  \"result\": {\n    \"positions\": [";
    const Positions& p = session.result->positions;
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      text << (i == 0 ? "\n      " : ",\n      ") << '[' << Json(p(i, 0)).dump() << ", " << Json(p(i, 1)).dump()
           << ", " << Json(p(i, 2)).dump() << ']';
    }
    text << (p.rows() == 0 ? "],\n" : "\n    ],\n");
    text << "    \"report\": " << Indented(session.result->report, 4) << "\n  },\n";
  }
  text << "  \"view\": " << Indented(session.view, 2) << "\n}\n";

  const std::string contents = text.str();
  WriteFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream stream(temporary, std::ios::binary);
    if (!stream) throw Error(path, "cannot be written");
    stream << contents;
    stream.close();
    if (!stream) throw Error(path, "writing failed (disk full?)");
  });
}

void CheckSessionMesh(Session& session, const Mesh& mesh, const std::string& where) {
  const int vertices = mesh.num_vertices();
  const int faces = mesh.num_faces();
  if (session.source_vertices > 0 &&
      (session.source_vertices != vertices || session.source_faces != faces)) {
    throw Error(where, fmt::format("the session was saved with a {}-vertex, {}-face mesh, but {} now "
                                   "has {} vertices and {} faces",
                                   session.source_vertices, session.source_faces, session.source,
                                   vertices, faces));
  }
  for (const auto& [name, field] : session.fields) {
    if (field.domain == "vertex" && field.values.size() != vertices) {
      throw Error(where, fmt::format("field '{}' has {} values, but the mesh has {} vertices", name,
                                     field.values.size(), vertices));
    }
  }
  if (session.result && session.result->positions.rows() > 0 && session.result->positions.rows() != vertices) {
    throw Error(where, fmt::format("the result has {} positions, but the mesh has {} vertices",
                                   session.result->positions.rows(), vertices));
  }
  session.source_vertices = vertices;
  session.source_faces = faces;
}

Mesh ReadSessionMesh(const std::string& path) {
  Session session = ReadSession(path);
  if (session.kind != SessionKind::kMesh) {
    throw Error(path, fmt::format("this is a '{}' session; only mesh sessions can be shown as a mesh",
                                  SessionKindName(session.kind)));
  }
  Mesh mesh = ReadMesh(session.source);
  CheckSessionMesh(session, mesh, path);
  if (session.result && session.result->positions.rows() > 0) mesh.SetPositions(session.result->positions);
  return mesh;
}

bool IsSessionFileName(const std::string& path) {
  const std::string name = Lower(fs::path(path).filename().string());
  const std::string suffix = ".session.json";
  return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace formwork
