// SPDX-License-Identifier: MIT
#include "formwork/panel_registration.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "formwork/error.h"

namespace formwork {
namespace {

// The free unknowns of a registration: rotation vector omega and translation t of the motion
// x -> R(omega) (x - b) + b + t applied after the current frame, then increments of the free
// shape parameters (their indices in `free_shape`).
struct Unknowns {
  const PanelPlacement& base;
  const Eigen::Vector3d& pivot;
  const std::vector<int>& free_shape;

  PanelPlacement Apply(const Eigen::VectorXd& x) const {
    PanelPlacement placement = base;
    const Eigen::Vector3d omega = x.head<3>();
    const double angle = omega.norm();
    const Eigen::Matrix3d rotation =
        angle > 0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    motion.linear() = rotation;
    motion.translation() = pivot - rotation * pivot + x.segment<3>(3);
    placement.frame = motion * base.frame;
    for (size_t k = 0; k < free_shape.size(); ++k) placement.shape[free_shape[k]] += x[6 + k];
    return placement;
  }
};

// Residuals of the local energy; false if the placement is invalid.
bool Residuals(const PanelType& type, const PanelPlacement& placement, const SegmentGeometry& segment,
               const RegistrationWeights& weights, bool centering, Eigen::VectorXd* r,
               PlacementMeasure* measure = nullptr) {
  if (!type.IsValidShape(placement.shape)) return false;
  const Eigen::Index n = segment.points.rows();
  r->resize(6 * n + (centering ? 3 : 0));
  const double s_div = std::sqrt(weights.div), s_kink = std::sqrt(weights.kink);
  const Eigen::Isometry3d to_canonical = placement.frame.inverse();
  const Eigen::Matrix3d& rotation = placement.frame.linear();
  double max_divergence = 0, max_cos_angle = 1;
  std::vector<double> divergences(static_cast<size_t>(n)), cos_angles(static_cast<size_t>(n));
  try {
    for (Eigen::Index l = 0; l < n; ++l) {
      const Eigen::Vector3d c = segment.points.row(l).transpose();
      const SurfacePoint foot = type.ClosestPoint(placement.shape, to_canonical * c);
      const Eigen::Vector3d x = placement.frame * foot.point;
      Eigen::Vector3d normal = rotation * foot.normal;
      const Eigen::Vector3d target = segment.normals.row(l).transpose();
      if (normal.dot(target) < 0) normal = -normal;
      r->segment<3>(6 * l) = s_div * (c - x);
      r->segment<3>(6 * l + 3) = s_kink * (target - normal);
      divergences[l] = (c - x).norm();
      cos_angles[l] = std::clamp(normal.dot(target), -1.0, 1.0);
      max_divergence = std::max(max_divergence, divergences[l]);
      max_cos_angle = std::min(max_cos_angle, cos_angles[l]);
    }
  } catch (const Error&) {
    return false;
  }
  if (centering) {
    const Eigen::Vector3d axis = rotation.col(2);
    const Eigen::Vector3d offset = segment.barycenter - placement.frame.translation();
    r->tail<3>() = std::sqrt(weights.cen) * (offset - axis.dot(offset) * axis);
  }
  if (!r->allFinite()) return false;
  if (measure) {
    measure->valid = true;
    measure->max_divergence = max_divergence;
    measure->max_angle = std::acos(max_cos_angle);
    measure->energy = r->squaredNorm();
    measure->divergences = std::move(divergences);
    measure->angles.resize(cos_angles.size());
    for (size_t l = 0; l < cos_angles.size(); ++l) measure->angles[l] = std::acos(cos_angles[l]);
  }
  return true;
}

}  // namespace

PlacementMeasure MeasurePlacement(const PanelType& type, const PanelPlacement& placement,
                                  const SegmentGeometry& segment, const RegistrationWeights& weights) {
  PlacementMeasure measure;
  Eigen::VectorXd r;
  Residuals(type, placement, segment, weights, type.uses_centering(), &r, &measure);
  return measure;
}

PlacementMeasure RegisterPanel(const PanelType& type, const SegmentGeometry& segment,
                               const RegistrationWeights& weights, ShapeFreedom freedom, int max_iterations,
                               PanelPlacement* placement) {
  const bool centering = type.uses_centering();
  std::vector<int> free_shape;
  const int num_shape = static_cast<int>(placement->shape.size());
  const int first_free = freedom == ShapeFreedom::kAll ? 0 : num_shape - type.num_placement_parameters();
  for (int k = std::max(first_free, 0); k < num_shape; ++k) free_shape.push_back(k);
  const Eigen::Index num_unknowns = 6 + static_cast<Eigen::Index>(free_shape.size());

  // Finite-difference steps: radians, metres relative to the segment size, shape relative.
  double extent = 0;
  for (Eigen::Index l = 0; l < segment.points.rows(); ++l) {
    extent = std::max(extent, (segment.points.row(l).transpose() - segment.barycenter).norm());
  }
  Eigen::VectorXd steps(num_unknowns);
  steps.head<3>().setConstant(1e-6);
  steps.segment<3>(3).setConstant(1e-6 * std::max(extent, 1e-3));
  for (size_t k = 0; k < free_shape.size(); ++k) {
    steps[6 + k] = 1e-6 * std::max(std::abs(placement->shape[free_shape[k]]), 1e-6);
  }

  Eigen::VectorXd r;
  PlacementMeasure best;
  if (!Residuals(type, *placement, segment, weights, centering, &r, &best)) return best;
  double cost = r.squaredNorm();
  double lambda = -1;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(num_unknowns);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const PanelPlacement base = *placement;
    const Unknowns unknowns{base, segment.barycenter, free_shape};
    Eigen::MatrixXd jacobian(r.size(), num_unknowns);
    Eigen::VectorXd plus, minus;
    for (Eigen::Index j = 0; j < num_unknowns; ++j) {
      Eigen::VectorXd x = zero;
      x[j] = steps[j];
      const bool ok_plus = Residuals(type, unknowns.Apply(x), segment, weights, centering, &plus);
      x[j] = -steps[j];
      const bool ok_minus = Residuals(type, unknowns.Apply(x), segment, weights, centering, &minus);
      if (ok_plus && ok_minus) {
        jacobian.col(j) = (plus - minus) / (2 * steps[j]);
      } else if (ok_plus) {
        jacobian.col(j) = (plus - r) / steps[j];
      } else if (ok_minus) {
        jacobian.col(j) = (r - minus) / steps[j];
      } else {
        jacobian.col(j).setZero();
      }
    }
    const Eigen::MatrixXd normal_matrix = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * r;
    if (gradient.lpNorm<Eigen::Infinity>() <= 1e-14 * (1 + cost)) break;
    if (lambda < 0) lambda = 1e-4 * std::max(normal_matrix.diagonal().maxCoeff(), 1e-30);
    bool accepted = false;
    for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
      Eigen::MatrixXd damped = normal_matrix;
      damped.diagonal() += lambda * (normal_matrix.diagonal().array() + 1e-12).matrix();
      const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
      if (!step.allFinite()) {
        lambda *= 8;
        continue;
      }
      const PanelPlacement trial = unknowns.Apply(step);
      Eigen::VectorXd trial_r;
      PlacementMeasure trial_measure;
      if (Residuals(type, trial, segment, weights, centering, &trial_r, &trial_measure) &&
          trial_r.squaredNorm() < cost) {
        const double decrease = cost - trial_r.squaredNorm();
        *placement = trial;
        r = trial_r;
        best = trial_measure;
        cost = trial_r.squaredNorm();
        lambda = std::max(lambda / 4, 1e-12);
        accepted = true;
        if (decrease <= 1e-10 * cost) return best;
      } else {
        lambda *= 8;
      }
    }
    if (!accepted) break;
  }
  return best;
}

Eigen::Isometry3d VariantFrame(const LocalFrame& segment, int variant) {
  if (variant < 0 || variant > 7) throw Error("VariantFrame", "variant must be in 0..7");
  // Variant v is z = s P(M (x, y)) in the segment's principal coordinates, i.e. the canonical
  // point A p with A = diag(M, s) lies on the mold (SymmetricVariants' order).
  static const int kM[8][4] = {{1, 0, 0, 1},  {0, -1, 1, 0}, {-1, 0, 0, -1}, {0, 1, -1, 0},
                               {1, 0, 0, -1}, {0, 1, 1, 0},  {-1, 0, 0, 1},  {0, -1, -1, 0}};
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  a(0, 0) = kM[variant][0];
  a(0, 1) = kM[variant][1];
  a(1, 0) = kM[variant][2];
  a(1, 1) = kM[variant][3];
  a(2, 2) = variant < 4 ? 1 : -1;
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() = segment.axes * a.transpose();
  frame.translation() = segment.origin;
  return frame;
}

}  // namespace formwork
