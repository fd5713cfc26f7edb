// SPDX-License-Identifier: MIT
// Local registration of a mold to one segment (thesis 4.3.2): the rigid motion T_i, and the
// shape parameters that are free, minimizing the local divergence, kink and centering energies
// (the local versions of 4.3, 4.4 and 4.6) over the segment's curve-network samples and their
// normals. Also the measures the discrete step compares with the thresholds, and the initial
// placement of a mold on a segment from the 6D metric's symmetric variant (Appendix B).
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "formwork/panel_metric.h"
#include "formwork/panel_type.h"

namespace formwork {

/// What local registration sees of a segment: its boundary samples c_l with unit normals n_l
/// (the average of the adjacent panels' normals in the current solution, or F's normals).
struct SegmentGeometry {
  Eigen::MatrixX3d points;   ///< n x 3, world
  Eigen::MatrixX3d normals;  ///< n x 3, unit
  Eigen::Vector3d barycenter = Eigen::Vector3d::Zero();  ///< b_i: mean of `points`
};

/// A mold placed on a segment: the full shape vector and T_i (canonical -> world).
struct PanelPlacement {
  Eigen::VectorXd shape;
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
};

/// Weights of the local energy: sum_l w_div |c_l - x_l|^2 + w_kink |n_l - n(x_l)|^2, plus
/// w_cen |b - p|^2 (4.6) when the type uses centering. Units as in 4.7 (metres, unit normals).
struct RegistrationWeights {
  double div = 1000.0;
  double kink = 13.1;
  double cen = 10.0;
};

/// How well a placement fits a segment.
struct PlacementMeasure {
  bool valid = false;  ///< false if the shape is invalid or a closest point failed
  double max_divergence = std::numeric_limits<double>::infinity();  ///< max_l |c_l - x_l|
  /// max_l angle between n_l and the panel normal at x_l (radians; the panel normal's sign is
  /// taken on n_l's side, since mold normals point to their centre of curvature).
  double max_angle = std::numeric_limits<double>::infinity();
  double energy = std::numeric_limits<double>::infinity();  ///< the local energy above
  /// Per sample of the segment (its order), for per-sample thresholds: |c_l - x_l| and the
  /// angle to n_l of which max_divergence and max_angle are the largest. Empty when invalid.
  std::vector<double> divergences, angles;
};

PlacementMeasure MeasurePlacement(const PanelType& type, const PanelPlacement& placement,
                                  const SegmentGeometry& segment, const RegistrationWeights& weights);

/// Which shape parameters registration may change: all of them (a new mold fitted to this
/// segment) or only the type's placement parameters (reusing a mold of the depot).
enum class ShapeFreedom { kPlacementOnly, kAll };

/// Minimizes the local energy from `placement` by Levenberg-Marquardt on the rigid motion
/// (rotation about the segment barycentre and translation: instantaneous velocities turned into
/// an exact rotation at every step) and the free shape parameters; Jacobians by central
/// differences of the closest points. Never leaves `placement` worse than it was (in energy)
/// nor invalid. Returns the measure of the final placement.
PlacementMeasure RegisterPanel(const PanelType& type, const SegmentGeometry& segment,
                               const RegistrationWeights& weights, ShapeFreedom freedom, int max_iterations,
                               PanelPlacement* placement);

/// The canonical -> world frame that lays a mold's principal frame onto a segment's principal
/// frame `segment` in symmetric variant `variant` (0..7, the order of SymmetricVariants): the
/// alignment the 6D distance of PanelMetricIndex::Query assumes.
Eigen::Isometry3d VariantFrame(const LocalFrame& segment, int variant);

}  // namespace formwork
