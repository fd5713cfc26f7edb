// SPDX-License-Identifier: MIT
#include "document_solve.h"

#include "formwork/session_solve.h"
#include "image_result.h"

namespace formwork_gui {

formwork::DeformationSetup MeshSolveSetup(const nlohmann::json& setup, const formwork::Mesh& input,
                                          const Eigen::VectorXd& adaptive_weights, const formwork::Positions* start) {
  formwork::DeformationSetup parsed = formwork::ParseDeformationSetup(setup, input, "constraints");
  parsed.weights.vertex_weights = adaptive_weights;
  // A result is a valid start for any constraints on the same input (Deform puts the hard
  // vertices at their new targets itself), so nothing checks which setup produced it.
  if (start != nullptr && start->rows() == input.num_vertices()) parsed.initial_positions = *start;
  return parsed;
}

formwork::SessionResult MeshSolveResult(const formwork::DeformationResult& result) {
  formwork::SessionResult stored;
  stored.positions = result.positions;
  stored.report = result.ToJson();
  return stored;
}

formwork::SessionResult ImageSolveResult(const formwork::Mesh& shown, const formwork::ImageDeformationResult& result) {
  formwork::SessionResult stored;
  stored.positions = MapThroughDeformation(shown.positions(), result.mesh.mesh.positions(), result.deformed,
                                           result.mesh.mesh.faces());
  stored.report = result.ToJson();
  return stored;
}

ImageSolveRecord ImageSolveRecordOf(const nlohmann::json& setup, const formwork::ImageDeformationResult& result) {
  return ImageSolveRecord{setup, formwork::ImageSessionResult(result)};
}

}  // namespace formwork_gui
