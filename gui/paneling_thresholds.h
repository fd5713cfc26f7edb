// SPDX-License-Identifier: MIT
// The per-vertex kink thresholds of a paneling session (thesis 4.4): the session field
// "kink_threshold_deg" (one value per vertex of the design's reference surface F, degrees),
// painted with the brush or computed from ground paths here. A run reads the design with that
// field through the engine's formwork::PanelingSessionDesign (paneling_session.h), the function
// SolveSession also calls, so a saved session solved from Python gives the panels of the GUI.
// The ground paths are part of the session's view state ("paneling": {"ground_paths": ...}),
// changed only through the document's undo stack (SetGroundPathsCommand, paneling_dock.h).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formwork/mesh.h"
#include "formwork/paneling_session.h"
#include "formwork/session.h"
#include "formwork/visibility.h"

namespace formwork_gui {

/// The session field of the painted or computed kink thresholds (degrees, per vertex of F).
inline constexpr const char* kKinkThresholdField = formwork::kKinkThresholdFieldName;

/// How ground paths turn into kink thresholds (VisibilityThreshold, adaptive_thresholds.h).
struct VisibilityKinkSettings {
  double min_deg = 1.0;  ///< where seen most and from nearest: tight
  double max_deg = 6.0;  ///< where unseen or seen from far only: loose
  double viewpoint_spacing = 2.0;
  double near = 0.0;
  double far = -1.0;  ///< <= 0: the bounding-box diagonal of F
  double full_visibility = 0.5;
};

/// The kink threshold of every vertex of `reference` from its visibility from `paths`, as the
/// engine maps a sample's visibility (degrees). Throws formwork::Error for bad paths or
/// settings (the engine's SampleViewpoints messages, min > max).
Eigen::VectorXd VisibilityKinkThresholds(const formwork::Mesh& reference,
                                         const std::vector<formwork::GroundPath>& paths,
                                         const VisibilityKinkSettings& settings, int num_threads);

/// Ground paths as the view state stores them: [{"points": [[x, y, z], ...], "eye_height_m": h}]
/// (the design file's `visibility.ground_paths` format).
nlohmann::json GroundPathsToJson(const std::vector<formwork::GroundPath>& paths);
/// The inverse; entries that do not parse are skipped (view state is not validated input).
std::vector<formwork::GroundPath> GroundPathsFromJson(const nlohmann::json& json);

}  // namespace formwork_gui
