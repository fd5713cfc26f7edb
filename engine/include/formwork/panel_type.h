// SPDX-License-Identifier: MIT
// A panel type: a family of architectural panel shapes (and the molds that make them) in the
// sense of chapter 4 of the thesis: plane, cylinder, paraboloid, torus, cubic, or a user's own.
// A panel is a canonical surface of the type, with shape parameters, placed by a rigid motion.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "formwork/parameter.h"

namespace formwork {

/// A point on a canonical panel surface and the unit normal there.
struct SurfacePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

/// A panel fitted to a set of points: shape parameters and the rigid motion from the canonical
/// frame to world coordinates (world = frame * canonical).
struct PanelFit {
  Eigen::VectorXd shape;
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  double rms_distance = 0;  ///< root mean square distance of the points to the fitted panel
};

/// A configured panel type. Instances come from PanelTypeDescriptor::create.
class PanelType {
 public:
  virtual ~PanelType() = default;

  /// Number of shape parameters of the canonical surface (0 for a plane, 1 for a cylinder).
  virtual int num_shape_parameters() const = 0;

  /// Closest point on the canonical surface with shape `shape` to `p`, both in the canonical
  /// frame, with the surface's unit normal there.
  virtual SurfacePoint ClosestPoint(const Eigen::VectorXd& shape, const Eigen::Vector3d& p) const = 0;

  /// Least-squares fit of a panel of this type to `points` (#P x 3, world coordinates, at least
  /// the type's minimum number of points). Throws formwork::Error if the points cannot
  /// determine a panel (too few, or all coincident).
  virtual PanelFit Fit(const Eigen::Matrix<double, Eigen::Dynamic, 3>& points) const = 0;

  /// Relative cost of making one new mold of this type (a plane is cheapest).
  virtual double mold_cost() const = 0;
};

/// A panel type: identity, documentation and declared parameters, and a factory.
struct PanelTypeDescriptor {
  std::string id;           ///< stable dotted lower-case id, e.g. "panel.plane"
  std::string label;
  std::string description;
  std::vector<ParameterSpec> parameters;
  std::function<std::unique_ptr<PanelType>(const ParameterValues&)> create;
};

}  // namespace formwork
