// SPDX-License-Identifier: MIT
// The deformed triangle as the conformal cost functions see it: vertices, unit normal, area A'
// and its gradient (Appendix A.1, eq. A.1), with the degeneracy test that makes Evaluate fail.
#pragma once

#include <Eigen/Core>

namespace formwork {
namespace energy_conformal {

/// A deformed triangle with A' <= kMinAreaRatio * A_f (A_f the reference area) counts as
/// collapsed. Relative to A_f, so the test does not depend on the mesh's units.
constexpr double kMinAreaRatio = 1e-12;

struct DeformedTriangle {
  Eigen::Vector3d vertices[3];
  Eigen::Vector3d unit_normal;     ///< (v1 - v0) x (v2 - v0), normalized
  double area = 0;                 ///< A'
  Eigen::Vector3d area_gradient[3];  ///< dA'/dv_i = 1/2 n x (v_{i+2} - v_{i+1})  (A.1)
};

/// Fills `triangle` from the three parameter blocks. Returns false (the cost function's
/// Evaluate must then return false) if A' <= kMinAreaRatio * `reference_area` or not finite:
/// on a surface in 3D, A' is unsigned, and a face can only flip by passing through A' = 0,
/// where all three conformal forms blow up or lose their derivatives.
bool MakeDeformedTriangle(double const* const* parameters, double reference_area,
                          DeformedTriangle* triangle);

}  // namespace energy_conformal
}  // namespace formwork
