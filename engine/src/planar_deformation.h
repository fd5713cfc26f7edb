// SPDX-License-Identifier: MIT
// Internal to formwork_engine: turning a deformation problem into a planar one (image
// deformation, thesis 3.5), used by Deform when DeformationSetup::planar is set.
#pragma once

#include <vector>

#include "formwork/mesh.h"

namespace ceres {
class Problem;
}

namespace formwork {

/// Checks that `reference` lies in a plane z = const with every face of non-zero signed area
/// in (x, y) (throws formwork::Error "deform: ..." otherwise), then, for every vertex block of
/// `positions` that is in `problem` and not constant, holds z with a SubsetManifold (two
/// unknowns per vertex), and adds per face a zero residual whose evaluation fails when the
/// face's signed area in (x, y) has lost the sign it has in `reference`: the line search then
/// rejects the trial point, so no solve returns a folded mesh. Call after all energies are added
/// and hard vertices are set constant.
void ConstrainToPlane(const Mesh& reference, double* positions, ceres::Problem& problem);

}  // namespace formwork
