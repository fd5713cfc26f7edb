// SPDX-License-Identifier: MIT
// The conformal energy of one face in the cotangent form (thesis eq. 3.9) as one scalar
// residual over the three deformed vertices, with analytic Jacobian; kept for comparison.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "reference_triangle.h"

namespace formwork {
namespace energy_conformal {

/// Eq. (3.9) with face weight w_f = k A_f / A_M:
///   E_conf_f = sum_u cot(alpha_u) |e'_u|^2 / (2 A'),
/// with cot(alpha_u) of the reference triangle and e'_u the deformed edge opposite vertex u.
/// A cotangent is negative at an obtuse angle, so the three terms cannot be separate residuals
/// (3.4); instead the residual is r = sqrt(w_f E_conf_f). It is well defined because E_conf_f
/// is the MIPS energy sigma1/sigma2 + sigma2/sigma1 >= 2 > 0, so the square root is smooth.
/// This is the unsplit formulation the thesis reports as slow for Gauss-Newton (3.4).
///
/// Parameter blocks: the three deformed vertices. Jacobians: row-major 1 x 3 per vertex.
/// Evaluate returns false on a collapsed or non-finite deformed triangle.
class CotangentCost final : public ceres::SizedCostFunction<1, 3, 3, 3> {
 public:
  CotangentCost(const ReferenceTriangle& reference, double face_weight);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double reference_area_;
  double face_weight_;
  Eigen::Vector3d cotangents_;
};

}  // namespace energy_conformal
}  // namespace formwork
