// SPDX-License-Identifier: MIT
// Internal to formwork_engine: a JSON value with its place in a document, for one-line errors
// naming the file and the entry, and the vertex selectors of docs/constraints.md. Shared by the
// constraints file (deformation_setup.cc) and the curvature filters file (curvature_filter_io.cc).
#pragma once

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "formwork/deformation_setup.h"
#include "formwork/error.h"
#include "formwork/mesh.h"
#include "formwork/selection.h"

namespace formwork {
namespace json_entry {

using Json = nlohmann::json;

/// Parses a JSON text read from `path`. Throws formwork::Error `empty_message` for a blank
/// text, and for a syntax error with the line it is on (nlohmann only reports a byte offset).
inline Json ParseJsonText(const std::string& text, const std::string& path, const char* empty_message = "the file is empty") {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw Error(path, empty_message);
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    const size_t offset = std::min<size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
    const std::string message = e.what();
    const size_t colon = message.rfind(": ");
    throw Error(SourceLocation(path, line),
                "invalid JSON: " + (colon == std::string::npos ? message : message.substr(colon + 2)));
  } catch (const Json::out_of_range& e) {
    // A number beyond double's range ("1e999"): nlohmann names the token but not where it is,
    // so the line is that of the token's first occurrence.
    const std::string message = e.what();
    const size_t open = message.find('\''), close = message.rfind('\'');
    int line = 0;
    if (open != std::string::npos && close > open + 1) {
      const size_t at = text.find(message.substr(open + 1, close - open - 1));
      if (at != std::string::npos) line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    }
    const size_t bracket = message.find("] ");
    const std::string what = bracket == std::string::npos ? message : message.substr(bracket + 2);
    throw Error(line > 0 ? SourceLocation(path, line) : path, "invalid JSON: " + what);
  }
}

/// Reads a JSON file; `what` names it in messages ("constraints file"). Throws formwork::Error
/// for a missing or empty file, and for a syntax error with the line it is on (nlohmann only
/// reports a byte offset).
inline Json ReadJsonFile(const std::string& path, const char* what) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw Error(path, std::string("cannot open the ") + what);
  std::ostringstream buffer;
  buffer << stream.rdbuf();
  return ParseJsonText(buffer.str(), path);
}

// A JSON value together with its place in the document ("constraints[2].patch.sphere"), so
// every check can say where it failed.
class Entry {
 public:
  Entry(const Json& value, std::string source, std::string where)
      : value_(value), source_(std::move(source)), where_(std::move(where)) {}

  const Json& value() const { return value_; }
  const std::string& where() const { return where_; }

  [[noreturn]] void Fail(const std::string& problem) const {
    throw Error(source_, where_.empty() ? problem : where_ + ": " + problem);
  }

  bool Has(const std::string& key) const { return value_.is_object() && value_.contains(key); }

  Entry Child(const std::string& key) const {
    if (!Has(key)) Fail(fmt::format("missing key '{}'", key));
    return Entry(value_.at(key), source_, where_.empty() ? key : where_ + "." + key);
  }
  Entry Element(size_t index) const {
    return Entry(value_.at(index), source_, fmt::format("{}[{}]", where_, index));
  }

  void RequireObject(const std::set<std::string>& allowed) const {
    if (!value_.is_object()) Fail("expected an object");
    for (const auto& [key, unused] : value_.items()) {
      if (allowed.count(key) == 0) {
        std::string names;
        for (const auto& name : allowed) names += (names.empty() ? "" : ", ") + name;
        Fail(fmt::format("unknown key '{}' (expected one of: {})", key, names));
      }
    }
  }

  double Number() const {
    if (!value_.is_number()) Fail(fmt::format("expected a number, got {}", value_.dump()));
    return value_.get<double>();
  }
  double PositiveNumber() const {
    const double v = Number();
    if (!(v > 0)) Fail(fmt::format("must be positive, got {}", v));
    return v;
  }
  double NonNegativeNumber() const {
    const double v = Number();
    if (!(v >= 0)) Fail(fmt::format("must not be negative, got {}", v));
    return v;
  }
  int Integer() const {
    if (!value_.is_number_integer()) Fail(fmt::format("expected an integer, got {}", value_.dump()));
    return value_.get<int>();
  }
  bool Boolean() const {
    if (!value_.is_boolean()) Fail(fmt::format("expected true or false, got {}", value_.dump()));
    return value_.get<bool>();
  }
  std::string String() const {
    if (!value_.is_string()) Fail(fmt::format("expected a string, got {}", value_.dump()));
    return value_.get<std::string>();
  }
  Eigen::Vector3d Vector3() const {
    if (!value_.is_array() || value_.size() != 3) Fail(fmt::format("expected [x, y, z], got {}", value_.dump()));
    Eigen::Vector3d v;
    for (size_t k = 0; k < 3; ++k) v[k] = Element(k).Number();
    return v;
  }
  std::vector<int> Integers() const {
    if (!value_.is_array()) Fail(fmt::format("expected a list of indices, got {}", value_.dump()));
    std::vector<int> out;
    for (size_t k = 0; k < value_.size(); ++k) out.push_back(Element(k).Integer());
    return out;
  }
  /// Runs a selector function, prefixing its error with this entry's place.
  template <typename F>
  auto Select(F&& select) const {
    try {
      return select();
    } catch (const Error& e) {
      Fail(e.what());
    }
  }

 private:
  const Json& value_;
  std::string source_;
  std::string where_;
};

// The one key of a selector object, e.g. {"box": {...}} -> "box".
inline std::string SelectorKind(const Entry& entry, const std::set<std::string>& kinds) {
  if (!entry.value().is_object() || entry.value().empty()) {
    entry.Fail("expected a selector object");
  }
  std::string kind;
  for (const auto& [key, unused] : entry.value().items()) {
    if (kinds.count(key) > 0) {
      if (!kind.empty()) entry.Fail(fmt::format("two selectors, '{}' and '{}': give one", kind, key));
      kind = key;
    }
  }
  if (kind.empty()) {
    std::string names;
    for (const auto& name : kinds) names += (names.empty() ? "" : ", ") + name;
    entry.Fail(fmt::format("no selector (expected one of: {})", names));
  }
  return kind;
}

inline std::vector<int> ParseVertexSelector(const Entry& entry, const Mesh& mesh) {
  if (entry.value().is_array()) return entry.Select([&] { return SelectVertices(mesh, entry.Integers()); });
  const std::string kind = SelectorKind(entry, {"box", "sphere", "below_plane", "list"});
  entry.RequireObject({kind});
  const Entry e = entry.Child(kind);
  if (kind == "box") {
    e.RequireObject({"min", "max"});
    const Eigen::Vector3d min = e.Child("min").Vector3(), max = e.Child("max").Vector3();
    return e.Select([&] { return SelectVerticesInBox(mesh, min, max); });
  }
  if (kind == "sphere") {
    e.RequireObject({"center", "radius"});
    const Eigen::Vector3d center = e.Child("center").Vector3();
    const double radius = e.Child("radius").PositiveNumber();
    return e.Select([&] { return SelectVerticesInSphere(mesh, center, radius); });
  }
  if (kind == "below_plane") {
    e.RequireObject({"point", "normal"});
    const Eigen::Vector3d point = e.Child("point").Vector3(), normal = e.Child("normal").Vector3();
    if (normal.norm() == 0) e.Child("normal").Fail("the normal must not be zero");
    return e.Select([&] { return SelectVerticesBelowPlane(mesh, point, normal); });
  }
  return e.Select([&] { return SelectVertices(mesh, e.Integers()); });
}

/// The `conformal_form` of a weights object: "incircle" (3.21), "cotangent" (3.9) or "angle" (3.11).
inline std::string ConformalForm(const Entry& form) {
  const std::string name = form.String();
  if (name != "incircle" && name != "cotangent" && name != "angle") {
    form.Fail(fmt::format("unknown form '{}' (expected incircle, cotangent or angle)", name));
  }
  return name;
}

/// Reads the `solver` object of a constraints file (docs/constraints.md) into setup.solver and
/// setup.reinitializations. Shared by constraints files and image constraints files, which
/// read their own `extra_keys` (accepted here, listed with the rest in the unknown-key error,
/// and otherwise ignored). Defined in deformation_setup.cc.
void ParseSolverEntry(const Entry& entry, DeformationSetup& setup, const std::set<std::string>& extra_keys = {});

}  // namespace json_entry
}  // namespace formwork
