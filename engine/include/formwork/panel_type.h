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

#include "formwork/panel_metric.h"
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

  /// Relative cost of making one new mold of this type (a plane is cheapest). Paneling uses the
  /// design's cost set instead (formwork/paneling_design.h); this is the type's own default.
  virtual double mold_cost() const = 0;

  /// The Taylor cubic of the canonical surface at the canonical origin, in the canonical frame
  /// (Appendix B; formwork/panel_metric.h): the origin lies on the surface with normal +z, the
  /// x and y axes are its principal directions and z points towards the centre of curvature of
  /// x (a >= |b| where the type allows it). The 6D pruning of the discrete paneling step
  /// compares these with the segments' cubics. Throws formwork::Error for an invalid shape.
  virtual PanelCubic TaylorCubic(const Eigen::VectorXd& shape) const = 0;

  /// How many of the last shape parameters place a panel on its mold rather than shape the
  /// mold (the torus: sigma, where on the meridian the panel centre lies, 4.3.1 "Panel
  /// Centering"). Panels made from one mold share the other parameters; each has its own
  /// placement parameters. 0 by default.
  virtual int num_placement_parameters() const { return 0; }

  /// Whether the centering energy (4.6) applies: false for surfaces on which a panel can slide
  /// without changing what the mold makes (the thesis exempts planes and cylinders).
  virtual bool uses_centering() const { return true; }

  /// Whether `shape` is a valid shape vector (right size, finite, within the type's domain,
  /// e.g. R > 0). The solvers reject trial shapes for which this is false.
  virtual bool IsValidShape(const Eigen::VectorXd& shape) const {
    return shape.size() == num_shape_parameters() && shape.allFinite();
  }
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
