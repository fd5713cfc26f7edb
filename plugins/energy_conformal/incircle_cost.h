// SPDX-License-Identifier: MIT
// The conformal energy of one face in the incircle virtual-subdivision form (thesis eq. 3.21,
// Fig. 3.10) as six 3-vector residuals over the three deformed vertices, with analytic Jacobian.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "reference_triangle.h"

namespace formwork {
namespace energy_conformal {

/// Eq. (3.21) with face weight w_f = k A_f / A_M (the area weighting of 3.10):
///   w_f E_conf_f = sum_u  w_f A_f / (3 |e_u|^2)  |e'_u|^2 / A'
///                + sum_u  w_f phi_f^2 / (12 A_f) |h'_u|^2 / A',
/// six positive rational quadratics. Each is one 3-vector residual, so |r|^2 is the term:
///   r_u     = sqrt(k / (3 A_M)) A_f / |e_u| * e'_u / sqrt(A')     (u = 0, 1, 2; residuals 0-8)
///   r_{3+u} = sqrt(k / (12 A_M)) phi_f      * h'_u / sqrt(A')     (residuals 9-17)
/// (w_f phi^2 / (12 A_f) = k phi^2 / (12 A_M): the 1/A_f cancels, so thin reference triangles do
/// not amplify rounding). h'_u uses the reference triangle's barycentric coefficients. At the
/// rest shape each group of three sums to w_f, so E_conf_f = 2, the minimum; the sum equals
/// the cotangent form (3.9) and the MIPS energy sigma1/sigma2 + sigma2/sigma1 exactly.
/// Splitting into six residuals is what makes Gauss-Newton converge quickly (3.4).
///
/// Parameter blocks: the face's three deformed vertices (3 doubles each, face order).
/// Jacobians: row-major 18 x 3 per vertex. Evaluate returns false on a collapsed or non-finite
/// deformed triangle (see MakeDeformedTriangle).
class IncircleCost final : public ceres::SizedCostFunction<18, 3, 3, 3> {
 public:
  /// `face_weight` = k A_f / A_M.
  IncircleCost(const ReferenceTriangle& reference, double face_weight);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double reference_area_;
  /// Row m: residual m / 3 is (sum_i coefficients_(m, i) v'_i) / sqrt(A').
  Eigen::Matrix<double, 6, 3> coefficients_;
};

}  // namespace energy_conformal
}  // namespace formwork
