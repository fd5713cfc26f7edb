// SPDX-License-Identifier: MIT
// Plugin "panel_cubic": cubic height-field panels, the custom molds of thesis chapter 4 (a
// segment no reusable mold covers gets its best-fit cubic).
//
// Canonical surface: z = P(x, y) = a x^2 + b y^2 + c x^3 + d x^2 y + e x y^2 + f y^3, the
// PanelCubic of formwork/panel_metric.h over the canonical xy-plane (shape = [a, b, c, d, e,
// f]), so its Taylor cubic at the origin is itself. Normal on the +z side.
// Closest point: damped Newton on the foot-point equations from (p.x, p.y), as panel.paraboloid.
// Fit: FitSegmentCubic of the points (PCA normal) for the principal frame and the six
// coefficients; Ceres refines them and the rigid frame on the signed point-to-surface
// distances (central numeric derivatives of the exact closest-point distance).
#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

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

constexpr const char* kId = "panel.cubic";
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// Height, gradient and Hessian of P at (x, y).
struct Jet {
  double z, zx, zy, zxx, zxy, zyy;
};

Jet Evaluate(const PanelCubic& P, const Eigen::Vector2d& u) {
  const double x = u.x(), y = u.y();
  Jet j;
  j.z = P.Evaluate(x, y);
  j.zx = 2 * P.a * x + 3 * P.c * x * x + 2 * P.d * x * y + P.e * y * y;
  j.zy = 2 * P.b * y + P.d * x * x + 2 * P.e * x * y + 3 * P.f * y * y;
  j.zxx = 2 * P.a + 6 * P.c * x + 2 * P.d * y;
  j.zxy = 2 * P.d * x + 2 * P.e * y;
  j.zyy = 2 * P.b + 2 * P.e * x + 6 * P.f * y;
  return j;
}

double HalfSquaredDistance(const PanelCubic& P, const Eigen::Vector3d& p, const Eigen::Vector2d& u) {
  return 0.5 * (p - Eigen::Vector3d(u.x(), u.y(), P.Evaluate(u.x(), u.y()))).squaredNorm();
}

// Gradient and Hessian of |p - S(u)|^2 / 2.
void Derivatives(const PanelCubic& P, const Eigen::Vector3d& p, const Eigen::Vector2d& u,
                 Eigen::Vector2d* gradient, Eigen::Matrix2d* hessian) {
  const Jet j = Evaluate(P, u);
  const Eigen::Vector3d r = p - Eigen::Vector3d(u.x(), u.y(), j.z);
  *gradient = Eigen::Vector2d(-(r.x() + j.zx * r.z()), -(r.y() + j.zy * r.z()));
  *hessian << 1.0 + j.zx * j.zx - j.zxx * r.z(), j.zx * j.zy - j.zxy * r.z(),
      j.zx * j.zy - j.zxy * r.z(), 1.0 + j.zy * j.zy - j.zyy * r.z();
}

Eigen::Vector2d FootPoint(const PanelCubic& P, const Eigen::Vector3d& p, Eigen::Vector2d u) {
  double lambda = 0;
  double value = HalfSquaredDistance(P, p, u);
  for (int iteration = 0; iteration < 200; ++iteration) {
    Eigen::Vector2d gradient;
    Eigen::Matrix2d hessian;
    Derivatives(P, p, u, &gradient, &hessian);
    const double scale = 1.0 + u.norm();
    if (gradient.norm() <= 1e-15 * scale * (1.0 + p.norm())) break;
    bool accepted = false;
    for (int attempt = 0; attempt < 60 && !accepted; ++attempt) {
      const Eigen::Matrix2d damped = hessian + lambda * Eigen::Matrix2d::Identity();
      // Smallest eigenvalue of the symmetric 2x2 matrix in closed form.
      const double half_trace = 0.5 * (damped(0, 0) + damped(1, 1));
      const double half_gap = 0.5 * (damped(0, 0) - damped(1, 1));
      const double smallest = half_trace - std::sqrt(half_gap * half_gap + damped(0, 1) * damped(0, 1));
      if (smallest <= 1e-12 * (1.0 + hessian.norm())) {
        lambda = std::max(2.0 * lambda, 1e-3 + 2.0 * std::abs(smallest));
        continue;
      }
      const Eigen::Vector2d step = -damped.inverse() * gradient;
      const Eigen::Vector2d candidate = u + step;
      const double candidate_value = HalfSquaredDistance(P, p, candidate);
      if (candidate_value <= value || step.norm() <= 1e-12 * scale) {
        u = candidate;
        value = std::min(value, candidate_value);
        lambda *= 0.1;
        if (lambda < 1e-12) lambda = 0;
        accepted = true;
        if (step.norm() <= 1e-12 * scale && lambda == 0) return u;
      } else {
        lambda = std::max(4.0 * lambda, 1e-3);
      }
    }
    if (!accepted) break;
  }
  // Polish: undamped Newton steps while they reduce the foot-point residual.
  for (int iteration = 0; iteration < 8; ++iteration) {
    Eigen::Vector2d gradient, candidate_gradient;
    Eigen::Matrix2d hessian, unused;
    Derivatives(P, p, u, &gradient, &hessian);
    if (std::abs(hessian.determinant()) <= 1e-14 * (1.0 + hessian.squaredNorm())) break;
    const Eigen::Vector2d candidate = u - hessian.inverse() * gradient;
    Derivatives(P, p, candidate, &candidate_gradient, &unused);
    if (!(candidate_gradient.norm() < gradient.norm())) break;
    u = candidate;
  }
  return u;
}

PanelCubic ToCubic(const double* shape) {
  PanelCubic P;
  P.a = shape[0];
  P.b = shape[1];
  P.c = shape[2];
  P.d = shape[3];
  P.e = shape[4];
  P.f = shape[5];
  return P;
}

SurfacePoint CubicClosestPoint(const PanelCubic& P, const Eigen::Vector3d& p) {
  const Eigen::Vector2d starts[] = {{p.x(), p.y()}, {0.0, 0.0}, {p.x(), 0.0}, {0.0, p.y()}};
  Eigen::Vector2d best = FootPoint(P, p, starts[0]);
  double best_value = HalfSquaredDistance(P, p, best);
  // Within half the smallest radius of curvature that the height field can have on the disc
  // around the foot that holds p's other candidate feet (second derivatives bounded there), the
  // foot point is the closest point and the other starts cannot improve it.
  const double distance = std::sqrt(2.0 * best_value);
  const double disc = best.norm() + 2.0 * distance;
  const double curvature_bound = 2.0 * (std::abs(P.a) + std::abs(P.b)) +
                                 6.0 * (std::abs(P.c) + std::abs(P.d) + std::abs(P.e) + std::abs(P.f)) * disc;
  if (distance * curvature_bound < 0.5 && disc * curvature_bound < 1.0) {
    const Jet j = Evaluate(P, best);
    SurfacePoint result;
    result.point = Eigen::Vector3d(best.x(), best.y(), j.z);
    result.normal = Eigen::Vector3d(-j.zx, -j.zy, 1.0).normalized();
    return result;
  }
  for (int i = 1; i < 4; ++i) {
    const Eigen::Vector2d u = FootPoint(P, p, starts[i]);
    const double value = HalfSquaredDistance(P, p, u);
    if (value < best_value) {
      best = u;
      best_value = value;
    }
  }
  const Jet j = Evaluate(P, best);
  SurfacePoint result;
  result.point = Eigen::Vector3d(best.x(), best.y(), j.z);
  result.normal = Eigen::Vector3d(-j.zx, -j.zy, 1.0).normalized();
  return result;
}

struct CubicResidual {
  Eigen::Vector3d p0;
  bool operator()(const double* w, const double* t, const double* shape, double* residual) const {
    double q[3];
    IncrementedCanonicalPoint(p0, w, t, q);
    const Eigen::Vector3d point(q[0], q[1], q[2]);
    const SurfacePoint foot = CubicClosestPoint(ToCubic(shape), point);
    residual[0] = (point - foot.point).dot(foot.normal);
    return std::isfinite(residual[0]);
  }
};

struct TangentialGauge {
  double weight;
  template <typename T>
  bool operator()(const T* t, T* residual) const {
    residual[0] = T(weight) * t[0];
    residual[1] = T(weight) * t[1];
    return true;
  }
};

class CubicPanel final : public PanelType {
 public:
  explicit CubicPanel(double mold_cost) : mold_cost_(mold_cost) {}

  int num_shape_parameters() const override { return 6; }

  SurfacePoint ClosestPoint(const Eigen::VectorXd& shape, const Eigen::Vector3d& p) const override {
    if (shape.size() != 6) {
      throw Error(kId, "expects 6 shape parameters (a, b, c, d, e, f), got " + std::to_string(shape.size()));
    }
    if (!shape.allFinite() || !p.allFinite()) throw Error(kId, "non-finite shape or point");
    return CubicClosestPoint(ToCubic(shape.data()), p);
  }

  PanelFit Fit(const Points& points) const override {
    const Eigen::Index n = points.rows();
    const PanelFitStart principal = StartPanelFit(points, kId, "a cubic panel", 10);
    const Points normals = principal.normal.transpose().replicate(n, 1);
    const SegmentCubic segment = FitSegmentCubic(points, normals);
    const PanelCubic& start = segment.cubic;
    double shape[6] = {start.a, start.b, start.c, start.d, start.e, start.f};
    Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
    initial.linear() = segment.frame.axes;
    initial.translation() = segment.frame.origin;

    double w[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    ceres::Problem problem;
    const Eigen::Isometry3d to_initial = initial.inverse();
    for (Eigen::Index i = 0; i < n; ++i) {
      auto* cost = new ceres::NumericDiffCostFunction<CubicResidual, ceres::CENTRAL, 1, 3, 3, 6>(
          new CubicResidual{to_initial * Eigen::Vector3d(points.row(i).transpose())});
      problem.AddResidualBlock(cost, nullptr, w, t, shape);
    }
    const ceres::Solver::Options options = PanelFitSolverOptions(20);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    // Sliding the frame along the surface and re-expanding the cubic there changes the surface
    // only at fourth order, so on a gently curved segment the distances alone may let the origin
    // drift far (metres) from the points. If it left the points' spread, solve again from the
    // start with a weak pull of the tangential translation towards zero: the origin stays above
    // the centroid, where the mold is centred (4.6), and the fit is as good to that order.
    if (std::hypot(t[0], t[1]) > 0.5 * (principal.spread[1] + principal.spread[2])) {
      std::fill(w, w + 3, 0.0);
      std::fill(t, t + 3, 0.0);
      shape[0] = start.a, shape[1] = start.b, shape[2] = start.c, shape[3] = start.d, shape[4] = start.e,
      shape[5] = start.f;
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TangentialGauge, 2, 3>(new TangentialGauge{1e-3}),
                               nullptr, t);
      ceres::Solve(options, &problem, &summary);
    }
    if (!Eigen::Map<Eigen::Matrix<double, 6, 1>>(shape).allFinite()) throw Error(kId, "the fit diverged");

    Eigen::Isometry3d frame = ApplyFrameIncrement(initial, w, t);
    const PanelCubic cubic = ToCubic(shape);
    PanelFit fit;
    fit.shape = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(shape);
    fit.frame = frame;
    const Eigen::Isometry3d to_canonical = frame.inverse();
    double sum_squares = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d q = to_canonical * Eigen::Vector3d(points.row(i).transpose());
      sum_squares += (q - CubicClosestPoint(cubic, q).point).squaredNorm();
    }
    fit.rms_distance = std::sqrt(sum_squares / static_cast<double>(n));
    return fit;
  }

  double mold_cost() const override { return mold_cost_; }

  PanelCubic TaylorCubic(const Eigen::VectorXd& shape) const override {
    if (shape.size() != 6 || !shape.allFinite()) throw Error(kId, "expects 6 finite shape parameters (a..f)");
    return ToCubic(shape.data());
  }

 private:
  double mold_cost_;
};

void Register(PluginRegistrar& registrar) {
  PanelTypeDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Cubic";
  descriptor.description =
      "Cubic panels, the custom molds of thesis chapter 4: canonical surface z = PanelCubic "
      "over the canonical xy-plane (shape [a, b, c, d, e, f]); fitted from the segment's cubic and refined by "
      "Gauss-Newton on the exact point-to-surface distances.";
  descriptor.parameters.push_back(MoldCostParameter(5.0));
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<PanelType> {
    return std::make_unique<CubicPanel>(GetDouble(values, "mold_cost"));
  };
  registrar.AddPanelType(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("panel_cubic", formwork::Register)
