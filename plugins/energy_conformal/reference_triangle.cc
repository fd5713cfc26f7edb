// SPDX-License-Identifier: MIT
// Precomputation of the undeformed triangle for the conformal energy (3.9, 3.11, 3.21; Fig. 3.10).
#include "reference_triangle.h"

#include <Eigen/Geometry>

#include <cmath>

namespace formwork {
namespace energy_conformal {

ReferenceTriangle MakeReferenceTriangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                        const Eigen::Vector3d& p2) {
  const Eigen::Vector3d p[3] = {p0, p1, p2};
  ReferenceTriangle t;
  const Eigen::Vector3d cross = (p1 - p0).cross(p2 - p0);
  t.area = 0.5 * cross.norm();
  for (int u = 0; u < 3; ++u) t.edge_lengths[u] = (p[(u + 2) % 3] - p[(u + 1) % 3]).norm();
  t.perimeter = t.edge_lengths.sum();
  for (int u = 0; u < 3; ++u) {
    const Eigen::Vector3d a = p[(u + 1) % 3] - p[u], b = p[(u + 2) % 3] - p[u];
    // atan2 of |a x b| = 2 A_f and a . b is accurate for all angles, also near 0 and pi.
    const double dot = a.dot(b);
    t.angles[u] = std::atan2(2.0 * t.area, dot);
    t.cotangents[u] = dot / (2.0 * t.area);
  }
  // Incircle centre: barycentric coordinates (l_0, l_1, l_2) / phi (l_u opposite vertex u).
  const Eigen::Vector3d centre = t.edge_lengths / t.perimeter;
  const double semiperimeter = 0.5 * t.perimeter;
  for (int u = 0; u < 3; ++u) {
    const int j = (u + 1) % 3, k = (u + 2) % 3;
    // The incircle touches the edge from vertex j to vertex k at distance s - l_j from j.
    const double along = (semiperimeter - t.edge_lengths[j]) / t.edge_lengths[u];
    Eigen::Vector3d touch = Eigen::Vector3d::Zero();
    touch[j] = 1.0 - along;
    touch[k] = along;
    t.incircle.row(u) = (centre - touch).transpose();
  }
  return t;
}

}  // namespace energy_conformal
}  // namespace formwork
