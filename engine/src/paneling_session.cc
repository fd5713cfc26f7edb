// SPDX-License-Identifier: MIT
#include "formwork/paneling_session.h"

#include <cmath>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

PanelingDesign PanelingSessionDesign(const Session& session, const std::string& where) {
  PanelingDesign design = ReadPanelingDesign(session.source);
  const auto field = session.fields.find(kKinkThresholdFieldName);
  if (field == session.fields.end()) return design;
  const std::string name = fmt::format("field '{}'", kKinkThresholdFieldName);
  if (field->second.domain != "vertex") {
    throw Error(where, fmt::format("{} must be per vertex of the reference surface (domain \"vertex\"), got "
                                   "domain \"{}\"",
                                   name, field->second.domain));
  }
  const Eigen::VectorXd& values = field->second.values;
  const int vertices = design.reference.num_vertices();
  if (values.size() != vertices) {
    throw Error(where, fmt::format("{} has {} values, but the reference surface of {} has {} vertices", name,
                                   values.size(), session.source, vertices));
  }
  ThresholdInput kink;
  kink.source = ThresholdSource::kField;
  kink.entry = where + ": " + name;
  kink.values.reserve(static_cast<size_t>(vertices));
  for (Eigen::Index v = 0; v < values.size(); ++v) {
    // The design file's bounds for kink_deg (ParseAdaptiveThresholds): a threshold of 180
    // degrees or more would accept any fold.
    if (!std::isfinite(values[v]) || !(values[v] > 0) || !(values[v] < 180)) {
      throw Error(where, fmt::format("{}: vertex {} is {} degrees; kink thresholds must be > 0 and < 180", name, v,
                                     values[v]));
    }
    kink.values.push_back(values[v] * (M_PI / 180.0));
  }
  design.adaptive.kink = std::move(kink);
  return design;
}

}  // namespace formwork
