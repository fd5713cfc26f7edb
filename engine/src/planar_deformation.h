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

/// The faces a planar solve may move, each with the sign of its area in (x, y) in the
/// reference: a point where any of them has lost that sign (or has zero area) is folded and
/// must never be accepted.
class PlanarOrientation {
 public:
  /// True if every face that can move keeps its reference sign at `positions` (a #V x 3
  /// row-major array, the layout of the problem's vertex blocks). NaN fails.
  bool Holds(const double* positions) const;

  /// Adds one zero residual per movable face whose evaluation fails where the face is folded:
  /// a minimizer that knows nothing of Holds (Ceres' Levenberg-Marquardt) then rejects such
  /// points as it rejects any point a cost function refuses.
  void AddGuards(double* positions, ceres::Problem& problem) const;

  int num_faces() const { return static_cast<int>(signs_.size()); }

 private:
  friend PlanarOrientation ConstrainToPlane(const Mesh&, double*, ceres::Problem&);
  std::vector<int> corners_;    // 3 vertex indices per movable face
  std::vector<double> signs_;   // +1 or -1 per movable face
};

/// Checks that `reference` lies in a plane z = const with every face of non-zero signed area
/// in (x, y) (throws formwork::Error "deform: ..." otherwise), then, for every vertex block of
/// `positions` that is in `problem` and not constant, holds z with a SubsetManifold (two
/// unknowns per vertex). Returns the faces whose orientation the solve must keep (those with
/// all three vertices in the problem and at least one free); the caller enforces it, through
/// SolverOptions::point_is_admissible for Gauss-Newton or PlanarOrientation::AddGuards, so
/// that no solve returns a folded mesh. Call after all energies are added and hard vertices
/// are set constant.
PlanarOrientation ConstrainToPlane(const Mesh& reference, double* positions, ceres::Problem& problem);

}  // namespace formwork
