// SPDX-License-Identifier: MIT
// The angle form of the conformal energy of one face (thesis eq. 3.11) as three scalar residuals
// over the three deformed vertices, with the angle derivatives of Appendix A.1 (eq. A.3).
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "reference_triangle.h"

namespace formwork {
namespace energy_conformal {

/// Eq. (3.11) with face weight w_f = k A_f / A_M:
///   w_f E_conf_f = w_f sum_u (alpha'_u - alpha_u)^2,
/// residual u = sqrt(w_f) (alpha'_u - alpha_u). This is a different energy from (3.9)/(3.21):
/// it is 0 (not 2) at the rest shape and does not equal the MIPS energy away from it; it shares
/// the invariance under similarities of the deformed mesh. Kept for comparison (3.3.1).
///
/// Parameter blocks: the three deformed vertices. Jacobians: row-major 3 x 3 per vertex.
/// Evaluate returns false on a collapsed or non-finite deformed triangle (the angles' gradients
/// grow like 1/A' there).
class AngleCost final : public ceres::SizedCostFunction<3, 3, 3, 3> {
 public:
  AngleCost(const ReferenceTriangle& reference, double face_weight);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double reference_area_;
  double scale_;  ///< sqrt(w_f)
  Eigen::Vector3d angles_;
};

}  // namespace energy_conformal
}  // namespace formwork
