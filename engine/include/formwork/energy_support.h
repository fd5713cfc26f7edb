// SPDX-License-Identifier: MIT
// Checks and small helpers every energy block needs, shared by the built-in plugins and
// available to plugins written outside the source tree.
#pragma once

#include "formwork/energy_block.h"
#include "formwork/mesh.h"

namespace formwork {

/// Throws formwork::Error (owner `id`) unless `context.vertex_weights` is absent or holds
/// `num_vertices` finite values >= 0. Call it before adding residuals, so that bad input
/// leaves the problem untouched.
void CheckVertexWeights(const char* id, const EnergyContext& context, int num_vertices);

/// The adaptive weight of a per-face term: the mean of the weights of face `face`'s three
/// vertices (the EnergyContext contract), or 1 without per-vertex weights.
double FaceVertexWeight(const EnergyContext& context, const FaceIndices& faces, int face);

}  // namespace formwork
