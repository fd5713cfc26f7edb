// SPDX-License-Identifier: MIT
#include "constraint_set.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "formwork/error.h"
#include "formwork/selection.h"

namespace formwork_gui {

bool IsCurveType(const std::string& type) {
  return type == "length" || type == "normal_curvature" || type == "path_curvature";
}

formwork::SurfacePath CurvePath(const formwork::Mesh& mesh, const ToolConstraint& constraint) {
  return formwork::ShortestSurfacePath(mesh, constraint.control_vertices, constraint.closed);
}

int ConstraintSet::Add(ToolConstraint constraint) {
  items_.push_back(std::move(constraint));
  Q_EMIT Changed();
  return size() - 1;
}

void ConstraintSet::Replace(int index, ToolConstraint constraint) {
  items_.at(index) = std::move(constraint);
  Q_EMIT Changed();
}

void ConstraintSet::Remove(int index) {
  items_.erase(items_.begin() + index);
  Q_EMIT Changed();
}

void ConstraintSet::SetFixed(std::vector<int> vertices) {
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  fixed_ = std::move(vertices);
  kept_.erase("fixed");  // the tools' set replaces whatever selectors were fixed before
  Q_EMIT Changed();
}

bool ConstraintSet::holds_mesh() const {
  if (!fixed_.empty() || kept_.contains("fixed")) return true;
  return std::any_of(items_.begin(), items_.end(), [](const ToolConstraint& c) { return c.type == "position"; });
}

double ConstraintSet::position_weight() const {
  const nlohmann::json& weights = kept_.value("weights", nlohmann::json());
  if (weights.is_object()) {
    const nlohmann::json& position = weights.value("position", nlohmann::json());
    // A loaded setup's weights are its author's: without a position weight it has the
    // engine's default, as `formwork deform` would solve it.
    return position.is_number() ? position.get<double>() : 0.0;
  }
  return holds_mesh() ? 0.0 : kDriftPositionWeight;
}

void ConstraintSet::SetPositionWeight(double weight) {
  if (!std::isfinite(weight) || weight < 0) {
    throw formwork::Error("weights.position", "must be a finite number >= 0");
  }
  if (!kept_.contains("weights") || !kept_["weights"].is_object()) {
    kept_["weights"] = {{"conformal", 1.0}, {"areal", 1.0}};
  }
  kept_["weights"]["position"] = weight;
  Q_EMIT Changed();
}

void ConstraintSet::Clear() {
  items_.clear();
  fixed_.clear();
  kept_ = nlohmann::json::object();
  Q_EMIT Changed();
}

namespace {

bool IsIntList(const nlohmann::json& value) {
  if (!value.is_array()) return false;
  for (const nlohmann::json& v : value) {
    if (!v.is_number_integer()) return false;
  }
  return true;
}

// Whether every key of `entry` is one of `allowed`.
bool OnlyKeys(const nlohmann::json& entry, std::initializer_list<const char*> allowed) {
  for (const auto& item : entry.items()) {
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* key) { return item.key() == key; })) return false;
  }
  return true;
}

// The item the tools would have made for `entry`, or nothing when they cannot make it.
std::optional<ToolConstraint> ToolItem(const nlohmann::json& entry) {
  if (!entry.is_object() || !entry.contains("type") || !entry["type"].is_string()) return std::nullopt;
  ToolConstraint c;
  c.type = entry["type"].get<std::string>();
  if (entry.contains("name")) {
    if (!entry["name"].is_string()) return std::nullopt;
    c.name = entry["name"].get<std::string>();
  }
  if (entry.contains("weight")) {
    if (!entry["weight"].is_number()) return std::nullopt;
    c.weight = entry["weight"].get<double>();
  }
  const bool scalar = c.type != "position";
  if (scalar) {
    if (entry.contains("factor") == entry.contains("target")) return std::nullopt;
    const nlohmann::json& value = entry.contains("factor") ? entry["factor"] : entry["target"];
    if (!value.is_number()) return std::nullopt;
    c.use_factor = entry.contains("factor");
    c.value = value.get<double>();
  }
  if (IsCurveType(c.type)) {
    if (!OnlyKeys(entry, {"type", "name", "weight", "factor", "target", "path"})) return std::nullopt;
    const nlohmann::json& path = entry.value("path", nlohmann::json());
    if (!path.is_object() || !OnlyKeys(path, {"vertices", "closed"}) || !IsIntList(path.value("vertices", nlohmann::json()))) {
      return std::nullopt;
    }
    if (path.contains("closed") && !path["closed"].is_boolean()) return std::nullopt;
    c.control_vertices = path["vertices"].get<std::vector<int>>();
    c.closed = path.value("closed", false);
  } else if (c.type == "area") {
    if (!OnlyKeys(entry, {"type", "name", "weight", "factor", "target", "patch"})) return std::nullopt;
    const nlohmann::json& patch = entry.value("patch", nlohmann::json());
    if (!patch.is_object() || !OnlyKeys(patch, {"faces"}) || !IsIntList(patch.value("faces", nlohmann::json()))) {
      return std::nullopt;
    }
    c.faces = patch["faces"].get<std::vector<int>>();
  } else if (c.type == "position") {
    if (!OnlyKeys(entry, {"type", "name", "weight", "vertices", "translate"})) return std::nullopt;
    const nlohmann::json& translate = entry.value("translate", nlohmann::json());
    if (!IsIntList(entry.value("vertices", nlohmann::json())) || !translate.is_array() || translate.size() != 3) {
      return std::nullopt;
    }
    for (int k = 0; k < 3; ++k) {
      if (!translate[k].is_number()) return std::nullopt;
      c.translate[k] = translate[k].get<double>();
    }
    c.vertices = entry["vertices"].get<std::vector<int>>();
  } else {
    return std::nullopt;
  }
  return c;
}

}  // namespace

std::optional<int> ConstraintSet::FromSetupJson(const nlohmann::json& setup) {
  items_.clear();
  fixed_.clear();
  kept_ = nlohmann::json::object();
  std::optional<int> max_iterations;
  if (setup.is_object()) {
    for (const auto& item : setup.items()) {
      if (item.key() == "constraints") continue;
      if (item.key() == "fixed" && item.value().is_array() && item.value().size() == 1 && IsIntList(item.value()[0])) {
        fixed_ = item.value()[0].get<std::vector<int>>();
        continue;
      }
      kept_[item.key()] = item.value();
    }
    const nlohmann::json& solver = setup.value("solver", nlohmann::json());
    if (solver.is_object() && solver.contains("max_iterations") && solver["max_iterations"].is_number_integer()) {
      max_iterations = solver["max_iterations"].get<int>();
    }
    const nlohmann::json& constraints = setup.value("constraints", nlohmann::json());
    if (constraints.is_array()) {
      for (const nlohmann::json& entry : constraints) {
        std::optional<ToolConstraint> item = ToolItem(entry);
        if (!item) {
          item = ToolConstraint();
          item->type = entry.is_object() && entry.contains("type") && entry["type"].is_string()
                           ? entry["type"].get<std::string>()
                           : std::string("?");
          item->raw = entry;
        }
        items_.push_back(std::move(*item));
      }
    }
  }
  Q_EMIT Changed();
  return max_iterations;
}

nlohmann::json ConstraintSet::ToSetupJson(const SolveLimits& limits) const {
  nlohmann::json document = kept_;
  if (!document.contains("weights")) {
    document["weights"] = {{"conformal", 1.0}, {"areal", 1.0}};
    if (!holds_mesh()) document["weights"]["position"] = kDriftPositionWeight;
  }
  if (!fixed_.empty()) document["fixed"] = nlohmann::json::array({fixed_});
  nlohmann::json constraints = nlohmann::json::array();
  for (const ToolConstraint& c : items_) {
    if (!c.raw.is_null()) {
      constraints.push_back(c.raw);
      continue;
    }
    nlohmann::json entry = {{"type", c.type}};
    if (!c.name.empty()) entry["name"] = c.name;
    if (IsCurveType(c.type)) {
      entry["path"] = {{"vertices", c.control_vertices}, {"closed", c.closed}};
    } else if (c.type == "area") {
      entry["patch"] = {{"faces", c.faces}};
    } else if (c.type == "position") {
      entry["vertices"] = c.vertices;
      entry["translate"] = {c.translate.x(), c.translate.y(), c.translate.z()};
    }
    if (c.type != "position") entry[c.use_factor ? "factor" : "target"] = c.value;
    if (c.weight) entry["weight"] = *c.weight;
    constraints.push_back(std::move(entry));
  }
  document["constraints"] = std::move(constraints);
  if (!document.contains("solver") || !document["solver"].is_object()) document["solver"] = nlohmann::json::object();
  document["solver"]["max_iterations"] = limits.max_iterations;
  document["solver"]["threads"] = limits.threads;
  return document;
}

void ConstraintSet::SetOutcomes(const std::vector<formwork::ConstraintOutcome>& outcomes) {
  for (ToolConstraint& c : items_) {
    c.target_value.reset();
    c.achieved.reset();
  }
  static const std::string kPrefix = "constraints[";
  for (const formwork::ConstraintOutcome& outcome : outcomes) {
    if (outcome.label.rfind(kPrefix, 0) != 0) continue;
    const int index = std::atoi(outcome.label.c_str() + kPrefix.size());
    if (index < 0 || index >= size()) continue;
    items_[index].target_value = outcome.target;
    items_[index].achieved = outcome.achieved;
  }
  Q_EMIT OutcomesChanged();
}

void ConstraintSet::ClearOutcomes() {
  for (ToolConstraint& c : items_) {
    c.target_value.reset();
    c.achieved.reset();
  }
  Q_EMIT OutcomesChanged();
}

}  // namespace formwork_gui
