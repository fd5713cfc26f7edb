// SPDX-License-Identifier: MIT
// Plugin "panel_cylinder": cylindrical panels (single-curved molds) of thesis chapter 4.
//
// Canonical surface: the cylinder of radius R (shape = [R], R > 0) with its axis parallel to y
// through (0, 0, R): x^2 + (z - R)^2 = R^2. It passes through the origin with normal +z there
// and curves towards +z, so its Taylor cubic at the origin is CylinderCubic(R) of
// formwork/panel_metric.h (z = x^2 / (2R) + O(x^4)). Normals point towards the axis (the centre
// of curvature), the same convention as panel_metric.h.
//
// Fit: FitSegmentCubic of the points (with their PCA normal as the normals) gives the principal
// frame and R = 1 / (2a); Ceres then refines R and the rigid frame (an angle-axis and
// translation increment on the initial frame) on the signed point-to-surface distances.
#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "formwork/error.h"
#include "formwork/panel_metric.h"
#include "formwork/panel_fit_support.h"
#include "formwork/panel_type.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace {

constexpr const char* kId = "panel.cylinder";
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

SurfacePoint CylinderClosestPoint(double radius, const Eigen::Vector3d& p) {
  const Eigen::Vector2d d(p.x(), p.z() - radius);  // from the axis, in the xz-plane
  const double length = d.norm();
  SurfacePoint result;
  if (length == 0.0) {  // on the axis: every point of the circle is closest; take the origin's
    result.point = Eigen::Vector3d(0.0, p.y(), 0.0);
    result.normal = Eigen::Vector3d::UnitZ();
    return result;
  }
  const Eigen::Vector2d u = d / length;
  result.point = Eigen::Vector3d(radius * u.x(), p.y(), radius + radius * u.y());
  result.normal = Eigen::Vector3d(-u.x(), 0.0, -u.y());
  return result;
}

// Signed distance of a canonical point to the cylinder, positive on the side of the normal.
template <typename T>
T CylinderSignedDistance(const T& radius, const T* q) {
  using std::sqrt;
  const T rho = sqrt(q[0] * q[0] + (q[2] - radius) * (q[2] - radius));
  return radius - rho;
}

// Residual of one point: p0 is the point in the initial frame; the parameters are the
// increment (angle-axis w, translation t) with canonical = R(w)^T (p0 - t), and the radius.
struct CylinderResidual {
  Eigen::Vector3d p0;
  template <typename T>
  bool operator()(const T* w, const T* t, const T* radius, T* residual) const {
    T q[3];
    IncrementedCanonicalPoint(p0, w, t, q);
    residual[0] = CylinderSignedDistance(radius[0], q);
    return true;
  }
};

class CylinderPanel final : public PanelType {
 public:
  explicit CylinderPanel(double mold_cost) : mold_cost_(mold_cost) {}

  int num_shape_parameters() const override { return 1; }

  SurfacePoint ClosestPoint(const Eigen::VectorXd& shape, const Eigen::Vector3d& p) const override {
    CheckShape(shape);
    return CylinderClosestPoint(shape[0], p);
  }

  PanelFit Fit(const Points& points) const override {
    const Eigen::Index n = points.rows();
    const PanelFitStart start = StartPanelFit(points, kId, "a cylinder", 10);
    const Eigen::Vector3d& spread = start.spread;
    const Eigen::Vector3d pca_normal = start.normal;

    // Initial frame: principal frame of the segment's cubic, z towards the centre of curvature
    // of the more curved direction (refit with the other normal side if needed).
    Points normals = pca_normal.transpose().replicate(n, 1);
    SegmentCubic segment = FitSegmentCubic(points, normals);
    if (std::abs(segment.cubic.b) > std::abs(segment.cubic.a)) {
      normals = -normals;
      segment = FitSegmentCubic(points, normals);
    }
    const double extent = 2.0 * spread[2] + 2.0 * spread[1];
    double radius = segment.cubic.a > 0 ? 1.0 / (2.0 * segment.cubic.a) : 1e6 * extent;
    radius = std::min(radius, 1e6 * extent);
    Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
    initial.linear() = segment.frame.axes;
    initial.translation() = segment.frame.origin;

    // Refinement: angle-axis and translation increments on the initial frame, and R.
    double w[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    ceres::Problem problem;
    const Eigen::Isometry3d to_initial = initial.inverse();
    for (Eigen::Index i = 0; i < n; ++i) {
      auto* cost = new ceres::AutoDiffCostFunction<CylinderResidual, 1, 3, 3, 1>(
          new CylinderResidual{to_initial * Eigen::Vector3d(points.row(i).transpose())});
      problem.AddResidualBlock(cost, nullptr, w, t, &radius);
    }
    problem.SetParameterLowerBound(&radius, 0, 1e-9 * extent);
    const ceres::Solver::Options options = PanelFitSolverOptions(50);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (!std::isfinite(radius) || radius <= 0) throw Error(kId, "the fit diverged");


    PanelFit fit;
    fit.shape = Eigen::VectorXd::Constant(1, radius);
    fit.frame = ApplyFrameIncrement(initial, w, t);
    // Re-centre the frame along the axis at the points' mean, so the frame origin lies on the
    // panel (the axis direction is free).
    const Eigen::Isometry3d to_canonical = fit.frame.inverse();
    double mean_y = 0, sum_squares = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d q = to_canonical * Eigen::Vector3d(points.row(i).transpose());
      mean_y += q.y() / static_cast<double>(n);
      sum_squares += (q - CylinderClosestPoint(radius, q).point).squaredNorm();
    }
    fit.frame.translate(Eigen::Vector3d(0.0, mean_y, 0.0));
    fit.rms_distance = std::sqrt(sum_squares / static_cast<double>(n));
    return fit;
  }

  double mold_cost() const override { return mold_cost_; }

  PanelCubic TaylorCubic(const Eigen::VectorXd& shape) const override {
    CheckShape(shape);
    return CylinderCubic(shape[0]);
  }
  bool uses_centering() const override { return false; }
  bool IsValidShape(const Eigen::VectorXd& shape) const override {
    return shape.size() == 1 && std::isfinite(shape[0]) && shape[0] > 0;
  }

 private:
  static void CheckShape(const Eigen::VectorXd& shape) {
    if (shape.size() != 1) {
      throw Error(kId, "expects 1 shape parameter (R), got " + std::to_string(shape.size()));
    }
    if (!(shape[0] > 0) || !std::isfinite(shape[0])) {
      throw Error(kId, "radius must be positive and finite, got " + std::to_string(shape[0]));
    }
  }

  double mold_cost_;
};

void Register(PluginRegistrar& registrar) {
  PanelTypeDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Cylinder";
  descriptor.description =
      "Cylindrical panels (thesis chapter 4): canonical cylinder of radius R (shape [R]) with "
      "its axis along y through (0, 0, R), tangent to z = 0 at the origin; fitted from the "
      "segment's principal cubic (R = 1/(2a)) and refined by Gauss-Newton on the distances.";
  descriptor.parameters.push_back(MoldCostParameter(2.0));
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<PanelType> {
    return std::make_unique<CylinderPanel>(GetDouble(values, "mold_cost"));
  };
  registrar.AddPanelType(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("panel_cylinder", formwork::Register)
