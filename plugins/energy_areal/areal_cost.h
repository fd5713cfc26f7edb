// SPDX-License-Identifier: MIT
// The per-face residual of the areal energy (thesis eqs. 3.8 and 3.10) as a Ceres cost function
// over the three deformed vertex positions, with its analytic Jacobian (Appendix A.1, eq. A.1).
#pragma once

#include <ceres/sized_cost_function.h>

namespace formwork {
namespace energy_areal {

/// Deformed triangles with A' <= kMinAreaRatio * A (A the reference area) are treated as
/// collapsed: Evaluate returns false so the solver rejects the step. Relative to A, so the
/// test does not depend on the mesh's units.
constexpr double kMinAreaRatio = 1e-12;

/// One residual per face,
///   r = sqrt(k A_f / A_M) * (sqrt(A'_f / A_f) - sqrt(A_f / A'_f)),
/// so that r^2 = k A_f / A_M * (E_areal_f - 2) with E_areal_f = A_f/A'_f + A'_f/A_f (3.8), and the
/// sum over faces is k (E_areal_M - 2) with E_areal_M of (3.10). The constant 2 (the minimum of
/// 3.8, reached at A' = A) is dropped, which changes neither the minimizer nor the Gauss-Newton
/// step, and makes r vanish at the rest shape.
///
/// Parameter blocks: the three deformed vertices of the face (3 doubles each, face order).
/// Jacobians: row-major 1 x 3 per vertex.
/// Evaluate returns false if the deformed triangle is degenerate (A' <= kMinAreaRatio * A) or
/// not finite. On a surface in 3D, A' = |e'_12 x e'_13| / 2 is unsigned: a triangle cannot
/// become "negative"; a face flips over only by passing through A' = 0, where r -> -infinity,
/// so a line search that evaluates the path rejects it. A single large step that jumps over the
/// collapse to a flipped triangle of positive area is not detected by this energy.
class ArealCost final : public ceres::SizedCostFunction<1, 3, 3, 3> {
 public:
  /// `reference_area` A_f > 0; `scale` = sqrt(k A_f / A_M).
  ArealCost(double reference_area, double scale);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double reference_area_;
  double scale_;
};

}  // namespace energy_areal
}  // namespace formwork
