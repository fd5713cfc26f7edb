// SPDX-License-Identifier: MIT
// The per-vertex kink thresholds of a paneling session (thesis 4.4): the session field
// "kink_threshold_deg" (one value per vertex of the design's reference surface F, degrees),
// painted with the brush or computed from ground paths, and how a run uses it: the design is
// read from its file with that field as its `adaptive_thresholds.kink_deg.field`, the inline
// per-vertex array docs/paneling.md describes, so the engine interpolates it at every sample.
// The ground paths live in the session's view state ("paneling": {"ground_paths": ...}).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formwork/mesh.h"
#include "formwork/paneling_design.h"
#include "formwork/session.h"
#include "formwork/visibility.h"

namespace formwork_gui {

/// The session field of the painted or computed kink thresholds (degrees, per vertex of F).
inline constexpr const char* kKinkThresholdField = "kink_threshold_deg";

/// Reads the design of paneling session `session` (its source) for a run. With the field
/// kKinkThresholdField (a "vertex" field), its values replace the design's
/// `adaptive_thresholds.kink_deg` (the field source, inline). Throws formwork::Error naming the
/// design file and the entry (the engine's messages: a threshold <= 0, a count that is not F's).
formwork::PanelingDesign DesignForRun(const formwork::Session& session);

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
