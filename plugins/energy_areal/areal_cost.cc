// SPDX-License-Identifier: MIT
// Value and analytic Jacobian of the areal residual (thesis eqs. 3.8, 3.10; gradient of the face
// area from Appendix A.1, eq. A.1).
#include "areal_cost.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace formwork {
namespace energy_areal {

ArealCost::ArealCost(double reference_area, double scale)
    : reference_area_(reference_area), scale_(scale) {}

bool ArealCost::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> v0(parameters[0]), v1(parameters[1]), v2(parameters[2]);
  const Eigen::Vector3d normal = (v1 - v0).cross(v2 - v0);  // |normal| = 2 A'
  const double area = 0.5 * normal.norm();
  // The negated comparison also rejects NaN (non-finite positions).
  if (!(area > kMinAreaRatio * reference_area_) || !std::isfinite(area)) return false;

  // t = sqrt(A'/A); r = s (t - 1/t).
  const double t = std::sqrt(area / reference_area_);
  residuals[0] = scale_ * (t - 1.0 / t);
  if (!jacobians) return true;

  // dr/dA' = s (1 + 1/t^2) dt/dA' with dt/dA' = t / (2 A'), i.e. s (t + 1/t) / (2 A').
  const double dr_darea = scale_ * (t + 1.0 / t) / (2.0 * area);
  // (A.1): dA'/dv_i = 1/2 n x e_jk, with (i, j, k) cyclic and e_jk = v_k - v_j.
  const Eigen::Vector3d unit_normal = normal / normal.norm();
  const Eigen::Vector3d gradients[3] = {0.5 * unit_normal.cross(v2 - v1),
                                        0.5 * unit_normal.cross(v0 - v2),
                                        0.5 * unit_normal.cross(v1 - v0)};
  for (int i = 0; i < 3; ++i) {
    if (!jacobians[i]) continue;
    for (int c = 0; c < 3; ++c) jacobians[i][c] = dr_darea * gradients[i][c];
  }
  return true;
}

}  // namespace energy_areal
}  // namespace formwork
