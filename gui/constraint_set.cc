// SPDX-License-Identifier: MIT
#include "constraint_set.h"

#include <algorithm>
#include <cstdlib>
#include <utility>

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
  Q_EMIT Changed();
}

void ConstraintSet::Clear() {
  items_.clear();
  fixed_.clear();
  Q_EMIT Changed();
}

nlohmann::json ConstraintSet::ToSetupJson(const SolveLimits& limits, double conformal, double areal) const {
  nlohmann::json document = nlohmann::json::object();
  document["weights"] = {{"conformal", conformal}, {"areal", areal}};
  if (!fixed_.empty()) document["fixed"] = nlohmann::json::array({fixed_});
  nlohmann::json constraints = nlohmann::json::array();
  for (const ToolConstraint& c : items_) {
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
  document["solver"] = {{"max_iterations", limits.max_iterations}, {"threads", limits.threads}};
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
