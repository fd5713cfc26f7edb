// SPDX-License-Identifier: MIT
#include "adaptive_thresholds_json.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

namespace fs = std::filesystem;
using json_entry::Entry;

namespace {

constexpr double kDegree = M_PI / 180.0;

// A threshold value in the file's unit (mm or degrees): finite, > 0, and below 180 for angles.
double CheckedValue(const Entry& entry, double value, bool angle) {
  if (!std::isfinite(value)) entry.Fail(fmt::format("must be finite, got {}", value));
  if (!(value > 0)) entry.Fail(fmt::format("must be > 0, got {}", value));
  if (angle && !(value < 180)) entry.Fail(fmt::format("must be < 180, got {}", value));
  return value;
}

// {"list": [...]}, {"field": "file" or [...]}, {"visibility": [min, max]}; `unit` turns the
// file's unit into metres or radians.
ThresholdInput ParseInput(const Entry& entry, double unit, bool angle, int reference_vertices) {
  entry.RequireObject({"list", "field", "visibility"});
  if (entry.value().size() != 1) {
    entry.Fail("expected exactly one of \"list\", \"field\", \"visibility\"");
  }
  ThresholdInput input;
  const auto read_values = [&](const Entry& values) {
    if (!values.value().is_array()) {
      values.Fail(fmt::format("expected a list of numbers, got {}", values.value().dump().substr(0, 40)));
    }
    if (values.value().empty()) values.Fail("the list is empty");
    for (size_t k = 0; k < values.value().size(); ++k) {
      const Entry element = values.Element(k);
      input.values.push_back(unit * CheckedValue(element, element.Number(), angle));
    }
  };
  if (entry.Has("list")) {
    const Entry list = entry.Child("list");
    input.source = ThresholdSource::kList;
    input.entry = list.where();
    read_values(list);
    // The length is checked against the curve network (ResolveSampleThresholds).
  } else if (entry.Has("field")) {
    const Entry field = entry.Child("field");
    input.source = ThresholdSource::kField;
    input.entry = field.where();
    if (field.value().is_string()) {
      const std::string path = field.String();
      if (path.empty()) field.Fail("the path is empty");
      std::vector<double> values = field.Select([&] { return ReadVertexField(path); });
      for (size_t k = 0; k < values.size(); ++k) {
        if (!(values[k] > 0)) field.Fail(fmt::format("{}: value {} (vertex {}) must be > 0", path, values[k], k));
        if (angle && !(values[k] < 180)) field.Fail(fmt::format("{}: value {} (vertex {}) must be < 180", path, values[k], k));
        input.values.push_back(unit * values[k]);
      }
    } else {
      read_values(field);
    }
    if (static_cast<int>(input.values.size()) != reference_vertices) {
      field.Fail(fmt::format("has {} values, the reference surface has {} vertices (one value per vertex)",
                             input.values.size(), reference_vertices));
    }
  } else {
    const Entry range = entry.Child("visibility");
    input.source = ThresholdSource::kVisibility;
    input.entry = range.where();
    if (!range.value().is_array() || range.value().size() != 2) {
      range.Fail(fmt::format("expected [min, max], got {}", range.value().dump()));
    }
    const double low = CheckedValue(range.Element(0), range.Element(0).Number(), angle);
    const double high = CheckedValue(range.Element(1), range.Element(1).Number(), angle);
    if (low > high) range.Fail(fmt::format("min {} > max {}", low, high));
    input.min = unit * low;
    input.max = unit * high;
  }
  return input;
}

VisibilitySettings ParseVisibility(const Entry& entry, double scale) {
  entry.RequireObject({"ground_paths", "viewpoint_spacing_m", "near_m", "far_m", "full_visibility"});
  VisibilitySettings settings;
  const Entry paths = entry.Child("ground_paths");
  if (!paths.value().is_array() || paths.value().empty()) {
    paths.Fail(fmt::format("expected a non-empty list of paths, got {}", paths.value().dump().substr(0, 40)));
  }
  for (size_t p = 0; p < paths.value().size(); ++p) {
    const Entry path = paths.Element(p);
    path.RequireObject({"points", "eye_height_m"});
    const Entry points = path.Child("points");
    if (!points.value().is_array()) points.Fail("expected a list of [x, y, z] points");
    if (points.value().size() < 2) {
      points.Fail(fmt::format("a ground path needs at least 2 points, got {}", points.value().size()));
    }
    GroundPath ground;
    for (size_t k = 0; k < points.value().size(); ++k) {
      const Eigen::Vector3d point = points.Element(k).Vector3();
      if (!point.allFinite()) points.Element(k).Fail("must be finite");
      ground.points.push_back(scale * point);
    }
    if (path.Has("eye_height_m")) {
      const Entry eye = path.Child("eye_height_m");
      ground.eye_height = eye.Number();
      if (!(ground.eye_height > 0) || !std::isfinite(ground.eye_height)) {
        eye.Fail(fmt::format("must be > 0, got {}", ground.eye_height));
      }
    }
    settings.paths.push_back(std::move(ground));
  }
  if (entry.Has("viewpoint_spacing_m")) {
    const Entry spacing = entry.Child("viewpoint_spacing_m");
    settings.viewpoint_spacing = CheckedValue(spacing, spacing.Number(), false);
  }
  if (entry.Has("near_m")) {
    const Entry near = entry.Child("near_m");
    settings.near = near.Number();
    if (!(settings.near >= 0) || !std::isfinite(settings.near)) near.Fail(fmt::format("must be >= 0, got {}", settings.near));
  }
  if (entry.Has("far_m")) {
    const Entry far = entry.Child("far_m");
    settings.far = CheckedValue(far, far.Number(), false);
    if (settings.far < settings.near) far.Fail(fmt::format("must be >= near_m ({}), got {}", settings.near, settings.far));
  }
  if (entry.Has("full_visibility")) {
    const Entry full = entry.Child("full_visibility");
    settings.full_visibility = full.Number();
    if (!(settings.full_visibility > 0 && settings.full_visibility <= 1)) {
      full.Fail(fmt::format("must be in (0, 1], got {}", settings.full_visibility));
    }
  }
  return settings;
}

}  // namespace

std::vector<double> ReadVertexField(const std::string& path) {
  std::ifstream stream(path);
  if (!stream) throw Error(path, "cannot open the field file");
  std::vector<double> values;
  std::string line;
  for (int number = 1; std::getline(stream, line); ++number) {
    const std::string text = line.substr(0, line.find('#'));
    std::istringstream words(text);
    std::string word, extra;
    if (!(words >> word)) continue;
    char* end = nullptr;
    const double value = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0' || (words >> extra)) {
      throw Error(fmt::format("{}:{}", path, number), fmt::format("expected one number, got '{}'", text));
    }
    if (!std::isfinite(value)) throw Error(fmt::format("{}:{}", path, number), fmt::format("must be finite, got {}", word));
    values.push_back(value);
  }
  if (values.empty()) throw Error(path, "the field file has no values");
  return values;
}

AdaptiveThresholdDesign ParseAdaptiveThresholds(const Entry& entry, const std::string& design_path,
                                                const fs::path& base, double scale, int reference_vertices) {
  entry.RequireObject({"kink_deg", "divergence_mm", "deviation_mm", "visibility"});
  // Field file paths are relative to the design file: resolve them in a copy of the JSON.
  json_entry::Json resolved = entry.value();
  for (const char* key : {"kink_deg", "divergence_mm", "deviation_mm"}) {
    if (resolved.contains(key) && resolved[key].is_object() && resolved[key].contains("field") &&
        resolved[key]["field"].is_string()) {
      const fs::path path(resolved[key]["field"].get<std::string>());
      if (!path.empty() && !path.is_absolute() && !base.empty()) {
        resolved[key]["field"] = (base / path).lexically_normal().string();
      }
    }
  }
  const Entry root(resolved, design_path, entry.where());
  AdaptiveThresholdDesign design;
  if (root.Has("kink_deg")) design.kink = ParseInput(root.Child("kink_deg"), kDegree, true, reference_vertices);
  if (root.Has("divergence_mm")) {
    design.divergence = ParseInput(root.Child("divergence_mm"), 0.001, false, reference_vertices);
  }
  if (root.Has("deviation_mm")) {
    design.deviation = ParseInput(root.Child("deviation_mm"), 0.001, false, reference_vertices);
  }
  if (root.Has("visibility")) {
    design.visibility = ParseVisibility(root.Child("visibility"), scale);
  } else if (design.uses_visibility()) {
    root.Fail("a threshold comes from visibility but there is no \"visibility\" entry with the ground paths");
  }
  return design;
}

}  // namespace formwork
