// SPDX-License-Identifier: MIT
// Plugin "panel_torus": toroidal panels of thesis chapter 4.
//
// Canonical surface: shape = [R1, R2, sigma], the torus with meridian radius R1, parallel radius
// R2 (distance of the meridian centre from the axis) placed so that its point at angle sigma
// on the meridian (sigma = 0 on the outer equator, pi / 2 on top) is the origin, in the frame
// of TorusCubic of formwork/panel_metric.h: x along the meridian towards the outer equator, y
// along the parallel, z the inward normal (towards the meridian's centre (0, 0, R1)). Its
// Taylor cubic at the origin is TorusCubic(R1, R2, sigma). In these coordinates the torus axis
// has direction A = (-cos sigma, 0, -sin sigma) through O = (-R2 sin sigma, 0, R1 + R2 cos
// sigma). Normals point towards the meridian's centre. Intended for ring tori (R1 < R2); for
// others the closest point is that of the swept tube.
//
// Fit: FitSegmentCubic (PCA normal, z flipped if needed so that a > 0) gives the principal
// frame and a, b, e, from which a = 1/(2 R1), b = cos(sigma)/(2R), e = R2 sin(sigma)/(2 R^2 R1)
// are inverted; Ceres refines the shape and the rigid frame on the point-to-surface distances.
// Fits return sigma in [0, pi] (a half turn of the frame about z maps sigma to -sigma). Sliding
// the frame origin along the meridian changes sigma but not the surface, so sigma of a fit says
// where the origin ended up (near the segment's principal-frame origin), not a property of the
// torus; R1, R2 and the torus (centre, axis) are determined.
#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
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

constexpr const char* kId = "panel.torus";
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// Signed distance (positive on the normal's side, inside the tube) and, optionally, the foot.
template <typename T>
T TorusSignedDistance(const T& r1, const T& r2, const T& sigma, const T* q, T* foot = nullptr,
                      T* normal = nullptr) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T axis[3] = {-cos(sigma), T(0), -sin(sigma)};
  const T v[3] = {q[0] + r2 * sin(sigma), q[1], q[2] - r1 - r2 * cos(sigma)};
  const T h = v[0] * axis[0] + v[1] * axis[1] + v[2] * axis[2];
  T radial[3] = {v[0] - h * axis[0], v[1] - h * axis[1], v[2] - h * axis[2]};
  T rho = sqrt(radial[0] * radial[0] + radial[1] * radial[1] + radial[2] * radial[2]);
  if (!(rho > T(0))) {  // on the axis: any direction; take the one of the origin
    radial[0] = sin(sigma);
    radial[1] = T(0);
    radial[2] = -cos(sigma);
    rho = T(1);
  }
  // Nearest point of the ring of meridian centres, and the offset from it.
  const T c[3] = {q[0] - v[0] + r2 * radial[0] / rho, q[1] - v[1] + r2 * radial[1] / rho,
                  q[2] - v[2] + r2 * radial[2] / rho};
  const T d[3] = {q[0] - c[0], q[1] - c[1], q[2] - c[2]};
  const T length = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (foot) {
    for (int k = 0; k < 3; ++k) {
      const T u = length > T(0) ? d[k] / length : (k == 2 ? T(-1) : T(0));
      foot[k] = c[k] + r1 * u;
      normal[k] = -u;
    }
  }
  return r1 - length;
}

struct TorusResidual {
  Eigen::Vector3d p0;
  template <typename T>
  bool operator()(const T* w, const T* t, const T* shape, T* residual) const {
    T q[3];
    IncrementedCanonicalPoint(p0, w, t, q);
    residual[0] = TorusSignedDistance(shape[0], shape[1], shape[2], q);
    return true;
  }
};

SurfacePoint TorusClosestPoint(const Eigen::Vector3d& shape, const Eigen::Vector3d& p) {
  SurfacePoint result;
  const double q[3] = {p.x(), p.y(), p.z()};
  TorusSignedDistance(shape[0], shape[1], shape[2], q, result.point.data(), result.normal.data());
  return result;
}

class TorusPanel final : public PanelType {
 public:
  explicit TorusPanel(double mold_cost) : mold_cost_(mold_cost) {}

  int num_shape_parameters() const override { return 3; }

  SurfacePoint ClosestPoint(const Eigen::VectorXd& shape, const Eigen::Vector3d& p) const override {
    if (shape.size() != 3) {
      throw Error(kId, "expects 3 shape parameters (R1, R2, sigma), got " + std::to_string(shape.size()));
    }
    if (!(shape[0] > 0) || !(shape[1] > 0) || !shape.allFinite()) {
      throw Error(kId, "R1 and R2 must be positive and finite");
    }
    return TorusClosestPoint(Eigen::Vector3d(shape), p);
  }

  PanelFit Fit(const Points& points) const override {
    const Eigen::Index n = points.rows();
    const PanelFitStart start = StartPanelFit(points, kId, "a torus", 10);
    const Eigen::Vector3d& spread = start.spread;
    Points normals = start.normal.transpose().replicate(n, 1);
    SegmentCubic segment = FitSegmentCubic(points, normals);
    if (std::abs(segment.cubic.b) > std::abs(segment.cubic.a)) {
      normals = -normals;
      segment = FitSegmentCubic(points, normals);
    }
    const double extent = 2.0 * spread[2] + 2.0 * spread[1];
    const double a = std::max(segment.cubic.a, 1e-6 / extent);
    double shape[3];
    shape[0] = 1.0 / (2.0 * a);
    const double k = 2.0 * segment.cubic.b;                // cos(sigma) / R
    const double m = 2.0 * segment.cubic.e * shape[0];     // R2 sin(sigma) / R^2
    const double denominator = 1.0 - shape[0] * k;
    double radius = 1.0 / std::sqrt(k * k + (std::abs(denominator) > 1e-9 ? m * m / (denominator * denominator) : 0.0) + 1e-300);
    radius = std::min(radius, 1e6 * extent);
    double sigma = std::atan2(std::abs(denominator) > 1e-9 ? m * radius / denominator : 0.0, k * radius);
    shape[1] = std::max(radius - shape[0] * std::cos(sigma), 1e-3 * shape[0]);
    shape[2] = sigma;
    Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
    initial.linear() = segment.frame.axes;
    initial.translation() = segment.frame.origin;

    double w[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    ceres::Problem problem;
    const Eigen::Isometry3d to_initial = initial.inverse();
    for (Eigen::Index i = 0; i < n; ++i) {
      auto* cost = new ceres::AutoDiffCostFunction<TorusResidual, 1, 3, 3, 3>(
          new TorusResidual{to_initial * Eigen::Vector3d(points.row(i).transpose())});
      problem.AddResidualBlock(cost, nullptr, w, t, shape);
    }
    problem.SetParameterLowerBound(shape, 0, 1e-9 * extent);
    problem.SetParameterLowerBound(shape, 1, 1e-9 * extent);
    const ceres::Solver::Options options = PanelFitSolverOptions(50);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (!std::isfinite(shape[0]) || !std::isfinite(shape[1]) || !std::isfinite(shape[2])) {
      throw Error(kId, "the fit diverged");
    }

    Eigen::Isometry3d frame = ApplyFrameIncrement(initial, w, t);
    sigma = std::remainder(shape[2], 2.0 * M_PI);
    if (sigma < 0) {
      frame.rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
      sigma = -sigma;
    }
    const Eigen::Vector3d result_shape(shape[0], shape[1], sigma);

    PanelFit fit;
    fit.shape = result_shape;
    fit.frame = frame;
    const Eigen::Isometry3d to_canonical = frame.inverse();
    double sum_squares = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d q = to_canonical * Eigen::Vector3d(points.row(i).transpose());
      sum_squares += (q - TorusClosestPoint(result_shape, q).point).squaredNorm();
    }
    fit.rms_distance = std::sqrt(sum_squares / static_cast<double>(n));
    return fit;
  }

  double mold_cost() const override { return mold_cost_; }

  PanelCubic TaylorCubic(const Eigen::VectorXd& shape) const override {
    if (!IsValidShape(shape)) throw Error(kId, "expects 3 finite shape parameters (R1, R2, sigma), R1, R2 > 0");
    return TorusCubic(shape[0], shape[1], shape[2]);
  }
  // sigma says where on the meridian a panel sits: each panel made from a torus mold has its own.
  int num_placement_parameters() const override { return 1; }
  bool IsValidShape(const Eigen::VectorXd& shape) const override {
    return shape.size() == 3 && shape.allFinite() && shape[0] > 0 && shape[1] > 0;
  }

 private:
  double mold_cost_;
};

void Register(PluginRegistrar& registrar) {
  PanelTypeDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Torus";
  descriptor.description =
      "Toroidal panels (thesis chapter 4, Appendix B.1): shape [R1, R2, sigma], meridian radius, "
      "parallel radius and the angle of the panel centre on the meridian, in the frame of "
      "TorusCubic; fitted from the segment's principal cubic and refined by Gauss-Newton on the "
      "exact point-to-surface distances.";
  descriptor.parameters.push_back(MoldCostParameter(4.0));
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<PanelType> {
    return std::make_unique<TorusPanel>(GetDouble(values, "mold_cost"));
  };
  registrar.AddPanelType(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("panel_torus", formwork::Register)
