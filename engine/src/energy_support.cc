// SPDX-License-Identifier: MIT
// Shared checks of energy contexts (see energy_support.h).
#include "formwork/energy_support.h"

#include <cmath>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

void CheckVertexWeights(const char* id, const EnergyContext& context, int num_vertices) {
  if (!context.vertex_weights) return;
  const Eigen::VectorXd& weights = *context.vertex_weights;
  if (weights.size() != num_vertices) {
    throw Error(id, fmt::format("{} per-vertex weights for {} vertices", weights.size(), num_vertices));
  }
  for (int v = 0; v < num_vertices; ++v) {
    if (!(weights[v] >= 0) || !std::isfinite(weights[v])) {
      throw Error(id, fmt::format("per-vertex weight {} of vertex {} is not a finite value >= 0",
                                  weights[v], v));
    }
  }
}

double FaceVertexWeight(const EnergyContext& context, const FaceIndices& faces, int face) {
  if (!context.vertex_weights) return 1.0;
  const Eigen::VectorXd& weights = *context.vertex_weights;
  return (weights[faces(face, 0)] + weights[faces(face, 1)] + weights[faces(face, 2)]) / 3.0;
}

}  // namespace formwork
