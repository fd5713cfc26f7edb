// SPDX-License-Identifier: MIT
// Helpers for panel type plugins (panel_type.h): the checks and the principal-component start
// that every PanelType::Fit begins with, the Ceres settings and frame increment of the
// refinement that follows it, and the declared mold_cost parameter.
#pragma once

#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <ceres/rotation.h>
#include <ceres/solver.h>

#include "formwork/error.h"
#include "formwork/parameter.h"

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

/// Ceres settings of the refinement in PanelType::Fit: dense QR (a handful of unknowns), silent,
/// tolerances 1e-12 (the fits are exact to rounding on exact data within a few iterations).
inline ceres::Solver::Options PanelFitSolverOptions(int max_iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  options.gradient_tolerance = 1e-16;
  options.logging_type = ceres::SILENT;
  return options;
}

/// Where `p0`, a point in the initial frame, lies in the canonical frame of the refined panel:
/// q = R(w)^T (p0 - t) for the frame increment (angle-axis `w`, translation `t`) the refinement
/// solves for (see ApplyFrameIncrement). The one step every panel type's point residual starts
/// with; templated so Ceres' automatic differentiation can run through it.
template <typename T>
void IncrementedCanonicalPoint(const Eigen::Vector3d& p0, const T* w, const T* t, T* q) {
  const T shifted[3] = {T(p0.x()) - t[0], T(p0.y()) - t[1], T(p0.z()) - t[2]};
  const T minus_w[3] = {-w[0], -w[1], -w[2]};
  ceres::AngleAxisRotatePoint(minus_w, shifted, q);
}

/// `initial` followed by the increment the refinement solved for: rotation by the angle-axis
/// vector `w`, then translation `t` (both in the initial frame's coordinates).
inline Eigen::Isometry3d ApplyFrameIncrement(const Eigen::Isometry3d& initial, const double* w, const double* t) {
  Eigen::Isometry3d increment = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w_vector(w[0], w[1], w[2]);
  if (w_vector.norm() > 0) {
    increment.linear() = Eigen::AngleAxisd(w_vector.norm(), w_vector.normalized()).toRotationMatrix();
  }
  increment.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return initial * increment;
}

/// The `mold_cost` parameter every curved panel type declares, with the type's default.
inline ParameterSpec MoldCostParameter(double default_cost) {
  ParameterSpec cost;
  cost.name = "mold_cost";
  cost.type = ParameterType::kDouble;
  cost.default_value = default_cost;
  cost.minimum = 0.0;
  cost.tooltip =
      "Relative cost of one new mold (plane 1 < cylinder 2 < paraboloid 3 < torus 4 < cubic 5); "
      "the type's own default: paneling prices molds and panels by the design's cost set.";
  return cost;
}

}  // namespace formwork
