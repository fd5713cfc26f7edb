// SPDX-License-Identifier: MIT
// What the conformal energy needs of an undeformed triangle, computed once before the solve and
// shared by the three forms: area, edge lengths, inner angles and their cotangents (3.9, 3.11),
// and the incircle virtual subdivision of Fig. 3.10 as barycentric coefficients (3.21).
#pragma once

#include <Eigen/Core>

namespace formwork {
namespace energy_conformal {

/// Vertex order is the face's (0, 1, 2). Edge u is the edge opposite vertex u, directed from
/// vertex u+1 to vertex u+2 (indices mod 3): e_u = p_{u+2} - p_{u+1}.
struct ReferenceTriangle {
  double area = 0;                                  ///< A_f
  Eigen::Vector3d edge_lengths = Eigen::Vector3d::Zero();  ///< |e_u|
  double perimeter = 0;                             ///< phi_f = sum |e_u|
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();        ///< inner angle alpha_u at vertex u
  Eigen::Vector3d cotangents = Eigen::Vector3d::Zero();    ///< cot(alpha_u)
  /// Row u: barycentric coefficients of h_u = (incircle centre) - (point where the incircle
  /// touches edge u), i.e. h_u = sum_i incircle(u, i) p_i; each row sums to 0, so the same
  /// coefficients applied to deformed vertices give h'_u independently of translation.
  Eigen::Matrix3d incircle = Eigen::Matrix3d::Zero();
};

/// The quantities above for the triangle (p0, p1, p2). The triangle must have positive area
/// (the caller skips degenerate reference faces, whose weight A_f / A_M is 0).
ReferenceTriangle MakeReferenceTriangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                        const Eigen::Vector3d& p2);

}  // namespace energy_conformal
}  // namespace formwork
