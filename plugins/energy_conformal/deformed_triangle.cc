// SPDX-License-Identifier: MIT
// Deformed triangle area and its gradient (Appendix A.1, eq. A.1) for the conformal forms.
#include "deformed_triangle.h"

#include <Eigen/Geometry>

#include <cmath>

namespace formwork {
namespace energy_conformal {

bool MakeDeformedTriangle(double const* const* parameters, double reference_area,
                          DeformedTriangle* triangle) {
  DeformedTriangle& t = *triangle;
  for (int i = 0; i < 3; ++i) t.vertices[i] = Eigen::Map<const Eigen::Vector3d>(parameters[i]);
  const Eigen::Vector3d cross =
      (t.vertices[1] - t.vertices[0]).cross(t.vertices[2] - t.vertices[0]);
  const double norm = cross.norm();
  t.area = 0.5 * norm;
  // The negated comparison also rejects NaN positions.
  if (!(t.area > kMinAreaRatio * reference_area) || !std::isfinite(t.area)) return false;
  t.unit_normal = cross / norm;
  for (int i = 0; i < 3; ++i) {
    t.area_gradient[i] =
        0.5 * t.unit_normal.cross(t.vertices[(i + 2) % 3] - t.vertices[(i + 1) % 3]);
  }
  return true;
}

}  // namespace energy_conformal
}  // namespace formwork
