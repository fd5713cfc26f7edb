// SPDX-License-Identifier: MIT
// Plugin "panel_paraboloid": paraboloid panels of thesis chapter 4.
//
// Canonical surface: z = a x^2 + b y^2 (shape = [a, b], 1/length each; elliptic for a b > 0,
// hyperbolic for a b < 0). It is its own Taylor cubic at the origin, ParaboloidCubic(a, b) of
// formwork/panel_metric.h; the normal is the +z side, (-2 a x, -2 b y, 1) / norm. Fits return
// the canonical representative a >= |b| (x the more curved direction, z towards its centre of
// curvature), the convention of panel_metric.h; the same surface with the frame turned about z
// by 90 degrees or about x by 180 degrees has the shape (b, a) or (-a, -b).
//
// Closest point: damped Newton on the two foot-point equations (the gradient of
// |p - S(x, y)|^2 / 2), started from (p.x, p.y), with a Levenberg damping that keeps every step
// a descent step, then undamped Newton to 1e-12 relative.
// Fit: FitSegmentCubic of the points (PCA normal) for the principal frame and (a, b); Ceres
// refines a, b and the rigid frame on the signed point-to-surface distances (central numeric
// derivatives of the exact closest-point distance).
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

constexpr const char* kId = "panel.paraboloid";
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

Eigen::Vector3d Surface(double a, double b, const Eigen::Vector2d& u) {
  return Eigen::Vector3d(u.x(), u.y(), a * u.x() * u.x() + b * u.y() * u.y());
}

double HalfSquaredDistance(double a, double b, const Eigen::Vector3d& p, const Eigen::Vector2d& u) {
  return 0.5 * (p - Surface(a, b, u)).squaredNorm();
}

// Minimizes |p - S(u)|^2 / 2 from `u`; returns the foot point's parameters.
Eigen::Vector2d FootPoint(double a, double b, const Eigen::Vector3d& p, Eigen::Vector2d u) {
  double lambda = 0;
  double value = HalfSquaredDistance(a, b, p, u);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const Eigen::Vector3d r = p - Surface(a, b, u);
    const double x = u.x(), y = u.y();
    const Eigen::Vector2d gradient(-(r.x() + 2.0 * a * x * r.z()), -(r.y() + 2.0 * b * y * r.z()));
    Eigen::Matrix2d hessian;
    hessian << 1.0 + 4.0 * a * a * x * x - 2.0 * a * r.z(), 4.0 * a * b * x * y,
        4.0 * a * b * x * y, 1.0 + 4.0 * b * b * y * y - 2.0 * b * r.z();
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
      const double candidate_value = HalfSquaredDistance(a, b, p, candidate);
      // Near the minimum rounding makes the value flat; accept a tiny Newton step there.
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
  // Polish: undamped Newton steps while they reduce the foot-point residual (the gradient),
  // since near the minimum rounding hides the decrease of the distance itself.
  for (int iteration = 0; iteration < 8; ++iteration) {
    const Eigen::Vector3d r = p - Surface(a, b, u);
    const double x = u.x(), y = u.y();
    const Eigen::Vector2d gradient(-(r.x() + 2.0 * a * x * r.z()), -(r.y() + 2.0 * b * y * r.z()));
    Eigen::Matrix2d hessian;
    hessian << 1.0 + 4.0 * a * a * x * x - 2.0 * a * r.z(), 4.0 * a * b * x * y,
        4.0 * a * b * x * y, 1.0 + 4.0 * b * b * y * y - 2.0 * b * r.z();
    if (std::abs(hessian.determinant()) <= 1e-14 * (1.0 + hessian.squaredNorm())) break;
    const Eigen::Vector2d candidate = u - hessian.inverse() * gradient;
    const Eigen::Vector3d rc = p - Surface(a, b, candidate);
    const Eigen::Vector2d candidate_gradient(-(rc.x() + 2.0 * a * candidate.x() * rc.z()),
                                             -(rc.y() + 2.0 * b * candidate.y() * rc.z()));
    if (!(candidate_gradient.norm() < gradient.norm())) break;
    u = candidate;
  }
  return u;
}

SurfacePoint ParaboloidClosestPoint(double a, double b, const Eigen::Vector3d& p) {
  // Several starts guard against the local minima on the concave side; the first is the
  // vertical projection, which is the global foot point whenever p is near the surface.
  const Eigen::Vector2d starts[] = {{p.x(), p.y()}, {0.0, 0.0}, {p.x(), 0.0}, {0.0, p.y()}};
  Eigen::Vector2d best = FootPoint(a, b, p, starts[0]);
  double best_value = HalfSquaredDistance(a, b, p, best);
  // A foot point closer than the reach (the smallest radius of curvature, 1 / (2 max(|a|,
  // |b|)), at the vertex) is the unique closest point: the other starts cannot find a better one.
  const double curvature = 2.0 * std::max(std::abs(a), std::abs(b));
  if (2.0 * best_value * curvature * curvature < 0.25) {
    SurfacePoint result;
    result.point = Surface(a, b, best);
    result.normal = Eigen::Vector3d(-2.0 * a * best.x(), -2.0 * b * best.y(), 1.0).normalized();
    return result;
  }
  for (int i = 1; i < 4; ++i) {
    const Eigen::Vector2d u = FootPoint(a, b, p, starts[i]);
    const double value = HalfSquaredDistance(a, b, p, u);
    if (value < best_value) {
      best = u;
      best_value = value;
    }
  }
  SurfacePoint result;
  result.point = Surface(a, b, best);
  result.normal = Eigen::Vector3d(-2.0 * a * best.x(), -2.0 * b * best.y(), 1.0).normalized();
  return result;
}

// Residual of one point: p0 in the initial frame; parameters the increment (angle-axis w,
// translation t, canonical = R(w)^T (p0 - t)) and the shape (a, b). Signed distance, positive
// on the +z side.
struct ParaboloidResidual {
  Eigen::Vector3d p0;
  bool operator()(const double* w, const double* t, const double* shape, double* residual) const {
    double q[3];
    IncrementedCanonicalPoint(p0, w, t, q);
    const Eigen::Vector3d point(q[0], q[1], q[2]);
    const SurfacePoint foot = ParaboloidClosestPoint(shape[0], shape[1], point);
    residual[0] = (point - foot.point).dot(foot.normal);
    return std::isfinite(residual[0]);
  }
};

class ParaboloidPanel final : public PanelType {
 public:
  explicit ParaboloidPanel(double mold_cost) : mold_cost_(mold_cost) {}

  int num_shape_parameters() const override { return 2; }

  SurfacePoint ClosestPoint(const Eigen::VectorXd& shape, const Eigen::Vector3d& p) const override {
    if (shape.size() != 2) {
      throw Error(kId, "expects 2 shape parameters (a, b), got " + std::to_string(shape.size()));
    }
    if (!shape.allFinite() || !p.allFinite()) throw Error(kId, "non-finite shape or point");
    return ParaboloidClosestPoint(shape[0], shape[1], p);
  }

  PanelFit Fit(const Points& points) const override {
    const Eigen::Index n = points.rows();
    const PanelFitStart start = StartPanelFit(points, kId, "a paraboloid", 10);
    const Points normals = start.normal.transpose().replicate(n, 1);
    const SegmentCubic segment = FitSegmentCubic(points, normals);
    double shape[2] = {segment.cubic.a, segment.cubic.b};
    Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
    initial.linear() = segment.frame.axes;
    initial.translation() = segment.frame.origin;

    double w[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    ceres::Problem problem;
    const Eigen::Isometry3d to_initial = initial.inverse();
    for (Eigen::Index i = 0; i < n; ++i) {
      auto* cost = new ceres::NumericDiffCostFunction<ParaboloidResidual, ceres::CENTRAL, 1, 3, 3, 2>(
          new ParaboloidResidual{to_initial * Eigen::Vector3d(points.row(i).transpose())});
      problem.AddResidualBlock(cost, nullptr, w, t, shape);
    }
    const ceres::Solver::Options options = PanelFitSolverOptions(50);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (!std::isfinite(shape[0]) || !std::isfinite(shape[1])) throw Error(kId, "the fit diverged");

    Eigen::Isometry3d frame = ApplyFrameIncrement(initial, w, t);

    // Canonical representative a >= |b|: turn about z by 90 degrees to swap (a, b), about x by
    // 180 degrees to negate both.
    double a = shape[0], b = shape[1];
    if (std::abs(b) > std::abs(a)) {
      frame.rotate(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()));
      std::swap(a, b);
    }
    if (a < 0) {
      frame.rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
      a = -a;
      b = -b;
    }
    // Re-orthonormalize the rotation against drift from the compositions.
    const Eigen::Quaterniond rotation(frame.linear());
    frame.linear() = rotation.normalized().toRotationMatrix();

    PanelFit fit;
    fit.shape = Eigen::Vector2d(a, b);
    fit.frame = frame;
    const Eigen::Isometry3d to_canonical = frame.inverse();
    double sum_squares = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d q = to_canonical * Eigen::Vector3d(points.row(i).transpose());
      sum_squares += (q - ParaboloidClosestPoint(a, b, q).point).squaredNorm();
    }
    fit.rms_distance = std::sqrt(sum_squares / static_cast<double>(n));
    return fit;
  }

  double mold_cost() const override { return mold_cost_; }

  PanelCubic TaylorCubic(const Eigen::VectorXd& shape) const override {
    if (shape.size() != 2 || !shape.allFinite()) throw Error(kId, "expects 2 finite shape parameters (a, b)");
    return ParaboloidCubic(shape[0], shape[1]);
  }

 private:
  double mold_cost_;
};

void Register(PluginRegistrar& registrar) {
  PanelTypeDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Paraboloid";
  descriptor.description =
      "Paraboloid panels (thesis chapter 4): canonical surface z = a x^2 + b y^2 (shape [a, b], "
      "fits return a >= |b|); fitted from the segment's principal cubic and refined by "
      "Gauss-Newton on the exact point-to-surface distances.";
  descriptor.parameters.push_back(MoldCostParameter(3.0));
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<PanelType> {
    return std::make_unique<ParaboloidPanel>(GetDouble(values, "mold_cost"));
  };
  registrar.AddPanelType(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("panel_paraboloid", formwork::Register)
