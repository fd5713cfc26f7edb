// SPDX-License-Identifier: MIT
// Plugin "panel_cone": conical panels, parts of right circular cones (thesis Table 4.1, single
// curved: bent on a configurable mold, hot-wire cut foam). An example of a panel type written
// outside Formwork's source tree against the installed package: copy this folder, rename the
// ids and replace the geometry.
//
// Canonical surface: shape = [alpha, s], the right circular cone of half opening angle alpha
// (0 < alpha < pi/2) placed so that the point at distance s > 0 from the apex along a generator
// is the canonical origin, in the frame that formwork/panel_metric.h asks of every type:
//   y  along the generator, away from the apex (the apex is at (0, -s, 0)),
//   z  the unit normal at the origin, towards the axis (the centre of curvature),
//   x  = y cross z, along the parallel circle.
// The axis then has direction D = (0, cos alpha, sin alpha) through the apex. Normals point
// towards the axis everywhere. A cone is invariant under scaling about its apex, so every cone
// of one alpha is the same surface: alpha is the mold, s only says where on the mold a panel
// sits. s is therefore the type's placement parameter (like the torus' sigma): panels that
// share a mold share alpha and each has its own s.
//
// Taylor cubic at the origin (Appendix B; derivation): the cone is a ruled surface through the
// apex, so its height over the tangent plane is homogeneous of degree 1 about the apex,
// z = Y g(x / Y) with Y = y + s and g even (the cone is symmetric under x -> -x):
// z = g2 x^2 / Y + O(x^4). With 1/Y = (1 - y/s + ...) / s:
//   z = a x^2 + d x^2 y + O(4),  a = 1 / (2 s tan alpha),  d = -a / s,  b = c = e = f = 0.
// a is the normal curvature of the parallel (cos alpha / r with r = s sin alpha) halved; d says
// that the curvature decreases away from the apex. The example's test checks this against a
// cubic fitted to exact samples.
//
// Fit: FitSegmentCubic of the points gives the principal frame, a and d, hence the start
// s = -a / d and tan alpha = 1 / (2 a s) (y flipped first so that d < 0, i.e. y points away
// from the apex); Ceres refines alpha, s and the rigid frame on the signed point-to-cone
// distances. Derivatives by automatic differentiation: panel types need no analytic ones.
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <formwork/error.h>
#include <formwork/panel_fit_support.h>
#include <formwork/panel_metric.h>
#include <formwork/panel_type.h>
#include <formwork/plugin_api.h>

// Everything in an anonymous namespace: the module exports only its entry point (the loader
// opens modules with local symbols, and formwork_add_plugin hides the rest as well).
namespace {

using formwork::Error;
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

constexpr const char* kId = "panel.cone";
constexpr double kPi = 3.14159265358979323846;
// The open interval of alpha, kept away from the degenerate ends: alpha -> 0 is a line (a
// needle), alpha -> pi/2 is a plane (the apex runs off to infinity along y).
constexpr double kMinAlpha = 1e-6;
constexpr double kMaxAlpha = kPi / 2 - 1e-6;

// The cone of shape [alpha, s] in the canonical frame: apex, unit axis direction and the radial
// unit vector of the origin's meridian (used when a point lies on the axis).
struct Cone {
  Eigen::Vector3d apex;
  Eigen::Vector3d axis;
  Eigen::Vector3d origin_radial;
  double alpha;
};

Cone MakeCone(double alpha, double s) {
  return {Eigen::Vector3d(0.0, -s, 0.0), Eigen::Vector3d(0.0, std::cos(alpha), std::sin(alpha)),
          Eigen::Vector3d(0.0, std::sin(alpha), -std::cos(alpha)), alpha};
}

// The closest point on the (one-sheeted, apex-bounded) cone. By rotational symmetry it lies in
// the meridian half-plane through p, where the cone is the ray from the apex at angle alpha to
// the axis: project onto that ray, clamp at the apex.
formwork::SurfacePoint ConeClosestPoint(const Cone& cone, const Eigen::Vector3d& p) {
  const Eigen::Vector3d u = p - cone.apex;
  const double h = u.dot(cone.axis);             // height along the axis
  Eigen::Vector3d radial = u - h * cone.axis;    // from the axis to p
  const double rho = radial.norm();
  // On the axis every meridian is equally close: take the origin's, so results are continuous
  // for points near the axis on the origin's side.
  radial = rho > 0 ? Eigen::Vector3d(radial / rho) : cone.origin_radial;
  const double ca = std::cos(cone.alpha), sa = std::sin(cone.alpha);
  const Eigen::Vector3d generator = ca * cone.axis + sa * radial;  // unit, away from the apex
  const double t = std::max(0.0, h * ca + rho * sa);
  formwork::SurfacePoint result;
  result.point = cone.apex + t * generator;
  // Perpendicular to the generator in the meridian plane, towards the axis. At the apex itself
  // (t = 0) the normal is not defined; this one is that of the meridian's generator.
  result.normal = sa * cone.axis - ca * radial;
  return result;
}

// Signed distance of a canonical point q to the cone's sheet, positive towards the axis (the
// normal side): the point's distance to the generator line in its meridian plane. Valid
// where the projection falls beyond the apex, which holds for points near a panel.
template <typename T>
T ConeSignedDistance(const T& alpha, const T& s, const T* q) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T ca = cos(alpha), sa = sin(alpha);
  const T u[3] = {q[0], q[1] + s, q[2]};
  const T h = u[1] * ca + u[2] * sa;
  // The radial vector itself, not |u|^2 - h^2, which rounding can make negative (a NaN that
  // stops the solver). The tiny constant keeps the derivative finite for a point on the axis.
  const T w[3] = {u[0], u[1] - h * ca, u[2] - h * sa};
  const T rho = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] + T(1e-300));
  return h * sa - rho * ca;
}

// Residual of one point for the refinement: p0 is the point in the initial frame; the
// parameters are the frame increment (angle-axis w, translation t, canonical = R(w)^T (p0 - t))
// and the shape.
struct ConeResidual {
  Eigen::Vector3d p0;
  template <typename T>
  bool operator()(const T* w, const T* t, const T* shape, T* residual) const {
    T q[3];
    formwork::IncrementedCanonicalPoint(p0, w, t, q);
    residual[0] = ConeSignedDistance(shape[0], shape[1], q);
    return true;
  }
};

class ConePanel final : public formwork::PanelType {
 public:
  explicit ConePanel(double mold_cost) : mold_cost_(mold_cost) {}

  int num_shape_parameters() const override { return 2; }
  // s (the last parameter) places a panel on its mold; alpha is the mold.
  int num_placement_parameters() const override { return 1; }
  // Centering (4.6) applies: sliding a panel along the generator changes its curvature, so
  // where it sits on the mold matters (unlike the cylinder, which the thesis exempts).

  bool IsValidShape(const Eigen::VectorXd& shape) const override {
    return shape.size() == 2 && shape.allFinite() && shape[0] >= kMinAlpha && shape[0] <= kMaxAlpha &&
           shape[1] > 0;
  }

  formwork::SurfacePoint ClosestPoint(const Eigen::VectorXd& shape, const Eigen::Vector3d& p) const override {
    CheckShape(shape);
    return ConeClosestPoint(MakeCone(shape[0], shape[1]), p);
  }

  formwork::PanelCubic TaylorCubic(const Eigen::VectorXd& shape) const override {
    CheckShape(shape);
    formwork::PanelCubic cubic;
    cubic.a = 1.0 / (2.0 * shape[1] * std::tan(shape[0]));
    cubic.d = -cubic.a / shape[1];
    return cubic;
  }

  double mold_cost() const override { return mold_cost_; }

  formwork::PanelFit Fit(const Points& points) const override {
    const Eigen::Index n = points.rows();
    // 10 points: FitSegmentCubic needs them for its ten coefficients.
    const formwork::PanelFitStart start = formwork::StartPanelFit(points, kId, "a cone", 10);
    const double extent = 2.0 * start.spread[2] + 2.0 * start.spread[1];

    // Principal frame of the segment's cubic with z towards the centre of curvature of the more
    // curved direction (refit with the other normal side if needed), as the cylinder does.
    Points normals = start.normal.transpose().replicate(n, 1);
    formwork::SegmentCubic segment = formwork::FitSegmentCubic(points, normals);
    if (std::abs(segment.cubic.b) > std::abs(segment.cubic.a)) {
      normals = -normals;
      segment = formwork::FitSegmentCubic(points, normals);
    }
    Eigen::Matrix3d axes = segment.frame.axes;
    double a = segment.cubic.a, d = segment.cubic.d;
    // y must point away from the apex (d < 0); a half turn about z keeps the frame right-handed
    // and maps d to -d.
    if (d > 0) {
      axes.col(0) = -axes.col(0);
      axes.col(1) = -axes.col(1);
      d = -d;
    }
    // Start values; nearly flat or nearly cylindrical segments get a far apex and a wide cone,
    // which the refinement then moves.
    a = std::max(a, 1e-6 / extent);
    double s = d < -1e-12 ? -a / d : 1e3 * extent;
    s = std::min(s, 1e3 * extent);
    double shape[2] = {std::clamp(std::atan(1.0 / (2.0 * a * s)), 10 * kMinAlpha, kMaxAlpha - 1e-3), s};

    Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
    initial.linear() = axes;
    initial.translation() = segment.frame.origin;

    double w[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    ceres::Problem problem;
    const Eigen::Isometry3d to_initial = initial.inverse();
    for (Eigen::Index i = 0; i < n; ++i) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ConeResidual, 1, 3, 3, 2>(
                                   new ConeResidual{to_initial * Eigen::Vector3d(points.row(i).transpose())}),
                               nullptr, w, t, shape);
    }
    problem.SetParameterLowerBound(shape, 0, kMinAlpha);
    problem.SetParameterUpperBound(shape, 0, kMaxAlpha);
    problem.SetParameterLowerBound(shape, 1, 1e-6 * extent);
    ceres::Solver::Summary summary;
    ceres::Solve(formwork::PanelFitSolverOptions(100), &problem, &summary);

    formwork::PanelFit fit;
    fit.shape = Eigen::Vector2d(shape[0], shape[1]);
    if (!IsValidShape(fit.shape)) throw Error(kId, "the fit diverged");
    fit.frame = formwork::ApplyFrameIncrement(initial, w, t);

    // Slide the origin along the generator to the points' mean position (the surface does not
    // change; s does), so s says where the panel sits on its mold and the frame origin lies
    // on the panel. Sliding by dy moves the origin to (0, dy, 0) and s to s + dy.
    const Eigen::Isometry3d to_canonical = fit.frame.inverse();
    double mean_y = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      mean_y += (to_canonical * Eigen::Vector3d(points.row(i).transpose())).y() / static_cast<double>(n);
    }
    mean_y = std::max(mean_y, -0.5 * fit.shape[1]);  // never past the apex
    fit.frame.translate(Eigen::Vector3d(0.0, mean_y, 0.0));
    fit.shape[1] += mean_y;

    const Cone cone = MakeCone(fit.shape[0], fit.shape[1]);
    const Eigen::Isometry3d to_final = fit.frame.inverse();
    double sum_squares = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d q = to_final * Eigen::Vector3d(points.row(i).transpose());
      sum_squares += (q - ConeClosestPoint(cone, q).point).squaredNorm();
    }
    fit.rms_distance = std::sqrt(sum_squares / static_cast<double>(n));
    return fit;
  }

 private:
  void CheckShape(const Eigen::VectorXd& shape) const {
    if (!IsValidShape(shape)) {
      throw Error(kId, "expects shape [alpha, s] with 0 < alpha < pi/2 (radians) and s > 0");
    }
  }

  double mold_cost_;
};

void Register(formwork::PluginRegistrar& registrar) {
  formwork::PanelTypeDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Cone";
  descriptor.description =
      "Conical panels, parts of right circular cones (thesis Table 4.1): canonical cone of half "
      "opening angle alpha with the origin at distance s from the apex along a generator "
      "(shape [alpha, s]; s places a panel on its mold); fitted from the segment's principal "
      "cubic (s = -a/d, tan alpha = 1/(2 a s)) and refined by Gauss-Newton on the distances. "
      "Out-of-tree example plugin (resources/plugin_examples/panel_cone).";
  // Between the cylinder (2) and the paraboloid (3): a configurable mold, like the cylinder's,
  // but no bending machine (Table 4.1).
  descriptor.parameters.push_back(formwork::MoldCostParameter(2.5));
  descriptor.create = [](const formwork::ParameterValues& values) -> std::unique_ptr<formwork::PanelType> {
    return std::make_unique<ConePanel>(formwork::GetDouble(values, "mold_cost"));
  };
  registrar.AddPanelType(std::move(descriptor));
}

}  // namespace

FORMWORK_PLUGIN("panel_cone", Register)
