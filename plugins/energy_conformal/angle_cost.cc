// SPDX-License-Identifier: MIT
// Value and analytic Jacobian of the angle form of the conformal energy (thesis eq. 3.11, angle
// derivatives as in Appendix A.1, eq. A.3).
#include "angle_cost.h"

#include <Eigen/Geometry>

#include <cmath>

#include "deformed_triangle.h"

namespace formwork {
namespace energy_conformal {

AngleCost::AngleCost(const ReferenceTriangle& reference, double face_weight)
    : reference_area_(reference.area), scale_(std::sqrt(face_weight)), angles_(reference.angles) {}

bool AngleCost::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  DeformedTriangle t;
  if (!MakeDeformedTriangle(parameters, reference_area_, &t)) return false;
  if (jacobians) {
    for (int i = 0; i < 3; ++i) {
      if (jacobians[i]) Eigen::Map<Eigen::Matrix3d>(jacobians[i]).setZero();
    }
  }
  const double sine_term = 2.0 * t.area;  // |a x b| for the two edges at any vertex
  for (int u = 0; u < 3; ++u) {
    const int j = (u + 1) % 3, k = (u + 2) % 3;
    const Eigen::Vector3d a = t.vertices[j] - t.vertices[u], b = t.vertices[k] - t.vertices[u];
    const double cosine_term = a.dot(b);
    residuals[u] = scale_ * (std::atan2(sine_term, cosine_term) - angles_[u]);
    if (!jacobians) continue;
    // alpha = atan2(s, c), s = n . (a x b), c = a . b, (a x b) along n for every vertex of the
    // face. ds = da . (b x n) + db . (n x a), dc = da . b + db . a, and
    // d alpha = (c ds - s dc) / (s^2 + c^2) with s^2 + c^2 = |a|^2 |b|^2. This is (A.3) written
    // without the perpendicular unit vectors, so it holds for obtuse angles too.
    const double denominator = a.squaredNorm() * b.squaredNorm();
    const Eigen::Vector3d d_a =
        (cosine_term * b.cross(t.unit_normal) - sine_term * b) / denominator;
    const Eigen::Vector3d d_b =
        (cosine_term * t.unit_normal.cross(a) - sine_term * a) / denominator;
    // Row u of the row-major 3 x 3 block of vertex i: d residual_u / d v'_i.
    const Eigen::Vector3d gradients[3] = {-(d_a + d_b), d_a, d_b};  // vertices u, j, k
    const int vertex[3] = {u, j, k};
    for (int n = 0; n < 3; ++n) {
      double* jacobian = jacobians[vertex[n]];
      if (!jacobian) continue;
      for (int c = 0; c < 3; ++c) jacobian[3 * u + c] = scale_ * gradients[n][c];
    }
  }
  return true;
}

}  // namespace energy_conformal
}  // namespace formwork
