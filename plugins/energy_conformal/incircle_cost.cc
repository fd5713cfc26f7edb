// SPDX-License-Identifier: MIT
// Value and analytic Jacobian of the incircle form of the conformal energy (thesis eq. 3.21).
#include "incircle_cost.h"

#include <cmath>

#include "deformed_triangle.h"

namespace formwork {
namespace energy_conformal {

IncircleCost::IncircleCost(const ReferenceTriangle& reference, double face_weight)
    : reference_area_(reference.area), coefficients_(Eigen::Matrix<double, 6, 3>::Zero()) {
  // face_weight = k A_f / A_M, so k / A_M = face_weight / A_f.
  const double k_over_total = face_weight / reference.area;
  for (int u = 0; u < 3; ++u) {
    // e'_u = v'_{u+2} - v'_{u+1}.
    const double edge_scale =
        std::sqrt(k_over_total / 3.0) * reference.area / reference.edge_lengths[u];
    coefficients_(u, (u + 1) % 3) = -edge_scale;
    coefficients_(u, (u + 2) % 3) = edge_scale;
    const double incircle_scale = std::sqrt(k_over_total / 12.0) * reference.perimeter;
    coefficients_.row(3 + u) = incircle_scale * reference.incircle.row(u);
  }
}

bool IncircleCost::Evaluate(double const* const* parameters, double* residuals,
                            double** jacobians) const {
  DeformedTriangle t;
  if (!MakeDeformedTriangle(parameters, reference_area_, &t)) return false;
  const double inv_sqrt_area = 1.0 / std::sqrt(t.area);
  Eigen::Vector3d linear[6];  // L_m = sum_i C(m, i) v'_i: the scaled e'_u and h'_u
  for (int m = 0; m < 6; ++m) {
    linear[m] = coefficients_(m, 0) * t.vertices[0] + coefficients_(m, 1) * t.vertices[1] +
                coefficients_(m, 2) * t.vertices[2];
    for (int c = 0; c < 3; ++c) residuals[3 * m + c] = linear[m][c] * inv_sqrt_area;
  }
  if (!jacobians) return true;
  // d(L / sqrt(A'))/dv_i = C(m, i) / sqrt(A') I - 1/2 A'^(-3/2) L (dA'/dv_i)^T.
  const double half_inv_area_32 = 0.5 * inv_sqrt_area / t.area;
  for (int i = 0; i < 3; ++i) {
    if (!jacobians[i]) continue;
    Eigen::Map<Eigen::Matrix<double, 18, 3, Eigen::RowMajor>> jacobian(jacobians[i]);
    for (int m = 0; m < 6; ++m) {
      jacobian.block<3, 3>(3 * m, 0) =
          coefficients_(m, i) * inv_sqrt_area * Eigen::Matrix3d::Identity() -
          half_inv_area_32 * linear[m] * t.area_gradient[i].transpose();
    }
  }
  return true;
}

}  // namespace energy_conformal
}  // namespace formwork
