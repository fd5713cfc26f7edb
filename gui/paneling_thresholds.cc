// SPDX-License-Identifier: MIT
#include "paneling_thresholds.h"

#include "formwork/adaptive_thresholds.h"
#include "formwork/error.h"

namespace formwork_gui {

Eigen::VectorXd VisibilityKinkThresholds(const formwork::Mesh& reference,
                                         const std::vector<formwork::GroundPath>& paths,
                                         const VisibilityKinkSettings& settings, int num_threads) {
  if (!(settings.min_deg > 0) || !(settings.max_deg >= settings.min_deg)) {
    throw formwork::Error("visibility thresholds", "need 0 < min <= max degrees");
  }
  if (paths.empty()) throw formwork::Error("visibility thresholds", "draw at least one ground path");
  const std::vector<Eigen::Vector3d> viewpoints = formwork::SampleViewpoints(paths, settings.viewpoint_spacing);
  const formwork::Positions& positions = reference.positions();
  const Eigen::MatrixX3d points = positions;
  const formwork::PointVisibility seen = formwork::ComputeVisibility(reference, points, viewpoints, num_threads);
  double far = settings.far;
  if (!(far > 0)) far = (points.colwise().maxCoeff() - points.colwise().minCoeff()).norm();
  Eigen::VectorXd thresholds(points.rows());
  for (Eigen::Index v = 0; v < points.rows(); ++v) {
    thresholds[v] = formwork::VisibilityThreshold(seen.visibility[v], seen.nearest[v], settings.min_deg,
                                                  settings.max_deg, settings.near, far, settings.full_visibility);
  }
  return thresholds;
}

nlohmann::json GroundPathsToJson(const std::vector<formwork::GroundPath>& paths) {
  nlohmann::json out = nlohmann::json::array();
  for (const formwork::GroundPath& path : paths) {
    nlohmann::json points = nlohmann::json::array();
    for (const Eigen::Vector3d& p : path.points) points.push_back({p.x(), p.y(), p.z()});
    out.push_back({{"points", points}, {"eye_height_m", path.eye_height}});
  }
  return out;
}

std::vector<formwork::GroundPath> GroundPathsFromJson(const nlohmann::json& json) {
  std::vector<formwork::GroundPath> paths;
  if (!json.is_array()) return paths;
  for (const nlohmann::json& entry : json) {
    if (!entry.is_object() || !entry.contains("points") || !entry["points"].is_array()) continue;
    formwork::GroundPath path;
    if (entry.contains("eye_height_m") && entry["eye_height_m"].is_number()) {
      path.eye_height = entry["eye_height_m"].get<double>();
    }
    for (const nlohmann::json& p : entry["points"]) {
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number()) continue;
      path.points.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    }
    if (!path.points.empty()) paths.push_back(std::move(path));
  }
  return paths;
}

}  // namespace formwork_gui
