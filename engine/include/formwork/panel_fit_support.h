// SPDX-License-Identifier: MIT
// Helpers for panel type plugins (panel_type.h): the checks and the principal-component start
// that every PanelType::Fit begins with.
#pragma once

#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "formwork/error.h"

namespace formwork {

/// The principal components of a point set that is good enough to fit a panel to.
struct PanelFitStart {
  Eigen::Vector3d normal;  ///< unit direction of least spread (the mean normal of a flat patch)
  Eigen::Vector3d spread;  ///< standard deviations along the principal axes, ascending
};

/// Checks `points` (#P x 3) for PanelType::Fit and returns their principal components. Throws
/// formwork::Error "<id>: ..." for fewer than `min_points` points, a non-finite coordinate, or
/// points that coincide or are collinear; `panel` names the surface in messages ("a cylinder").
inline PanelFitStart StartPanelFit(const Eigen::Matrix<double, Eigen::Dynamic, 3>& points, const std::string& id,
                                   const std::string& panel, int min_points) {
  const Eigen::Index n = points.rows();
  if (n < min_points) {
    throw Error(id, "needs at least " + std::to_string(min_points) + " points to fit " + panel + ", got " +
                        std::to_string(n));
  }
  if (!points.allFinite()) throw Error(id, "points contain a non-finite coordinate");
  const Eigen::RowVector3d centroid = points.colwise().mean();
  const Eigen::Matrix<double, Eigen::Dynamic, 3> centered = points.rowwise() - centroid;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(centered.transpose() * centered /
                                                              static_cast<double>(n));
  if (solver.info() != Eigen::Success) throw Error(id, "eigen decomposition failed");
  PanelFitStart start;
  start.spread = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  start.normal = solver.eigenvectors().col(0);
  // Spreads at rounding level of the coordinates mean "no extent" in that direction.
  const double noise = 64.0 * std::numeric_limits<double>::epsilon() * points.cwiseAbs().maxCoeff();
  if (start.spread[2] <= noise) {
    throw Error(id, "all " + std::to_string(n) + " points coincide; " + panel + " needs points spanning an area");
  }
  if (start.spread[1] <= noise + 1e-10 * start.spread[2]) {
    throw Error(id, "all " + std::to_string(n) + " points are collinear; " + panel + " needs points spanning an area");
  }
  return start;
}

}  // namespace formwork
