// SPDX-License-Identifier: MIT
// Value and analytic Jacobian of the cotangent form of the conformal energy (thesis eq. 3.9).
#include "cotangent_cost.h"

#include <cmath>

#include "deformed_triangle.h"

namespace formwork {
namespace energy_conformal {

CotangentCost::CotangentCost(const ReferenceTriangle& reference, double face_weight)
    : reference_area_(reference.area), face_weight_(face_weight),
      cotangents_(reference.cotangents) {}

bool CotangentCost::Evaluate(double const* const* parameters, double* residuals,
                             double** jacobians) const {
  DeformedTriangle t;
  if (!MakeDeformedTriangle(parameters, reference_area_, &t)) return false;
  // N = sum_u cot(alpha_u) |e'_u|^2, e'_u = v'_{u+2} - v'_{u+1}; E = N / (2 A').
  Eigen::Vector3d edges[3];
  double numerator = 0;
  for (int u = 0; u < 3; ++u) {
    edges[u] = t.vertices[(u + 2) % 3] - t.vertices[(u + 1) % 3];
    numerator += cotangents_[u] * edges[u].squaredNorm();
  }
  const double value = face_weight_ * numerator / (2.0 * t.area);  // w_f E_conf_f >= 2 w_f
  if (!(value > 0) || !std::isfinite(value)) return false;
  const double r = std::sqrt(value);
  residuals[0] = r;
  if (!jacobians) return true;
  // dN/dv'_{u+2} = 2 cot_u e'_u, dN/dv'_{u+1} = -2 cot_u e'_u.
  Eigen::Vector3d numerator_gradient[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                           Eigen::Vector3d::Zero()};
  for (int u = 0; u < 3; ++u) {
    numerator_gradient[(u + 2) % 3] += 2.0 * cotangents_[u] * edges[u];
    numerator_gradient[(u + 1) % 3] -= 2.0 * cotangents_[u] * edges[u];
  }
  // value = c N / A' with c = w_f / 2: d value = c (dN / A' - N dA' / A'^2); dr = d value / (2 r).
  const double c = 0.5 * face_weight_;
  for (int i = 0; i < 3; ++i) {
    if (!jacobians[i]) continue;
    const Eigen::Vector3d gradient =
        c * (numerator_gradient[i] / t.area - numerator * t.area_gradient[i] / (t.area * t.area)) /
        (2.0 * r);
    for (int k = 0; k < 3; ++k) jacobians[i][k] = gradient[k];
  }
  return true;
}

}  // namespace energy_conformal
}  // namespace formwork
