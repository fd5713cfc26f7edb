// SPDX-License-Identifier: MIT
// Plugin "energy_path_curvature": the curvature of a surface path itself, which the thesis
// constrains to zero on the fandisk (Fig. 3.13, bottom left: "it might be more desirable to
// constrain the curvature of the curve itself instead of the normal curvature of the surface,
// which significantly simplifies computation") and in the image corrections (Figs. 3.14, 3.15).
// The thesis gives no formula; this block uses, at each interior point j of the polyline with
// incoming and outgoing edges e1 = p_j - p_{j-1}, e2 = p_{j+1} - p_j,
//   kappa_j = |e2^ - e1^| / lbar_j = 2 sin(theta_j / 2) / lbar_j,   lbar_j = (|e1| + |e2|) / 2,
// theta_j the turning angle: the form of (3.17) with the path's unit tangents in place of the
// projected surface normals. It is exactly 1/r on a regular polygon inscribed in a circle of
// radius r, and 0 exactly on straight lines however the points are spaced. The energy follows
// (3.18): E = k sqrt(A_M) sum_j lbar_j (kappa_j' - kappahat_j)^2 with the reference lbar_j and
// mesh area A_M, so it is scale invariant (3.3.3).
//
// Residuals: where the target is 0 (the thesis's use), the 3-vector
//   r_j = sqrt(k sqrt(A_M) lbar_j w_j) (e2^ - e1^) / lbar_j',
// whose squared norm is the term and which is smooth through the straight configuration (the
// scalar |.| is not). Elsewhere the scalar r_j = sqrt(...) (kappa_j' - kappahat_j); at an
// exactly straight point its gradient does not exist and is reported as zero.
// Targets: selection.target (1/length) or targets_per_element with one value per interior
// point of the path as given: n - 2 for an open path (point j at index j - 1), n for a closed one.
#include <ceres/problem.h>

#include <cmath>
#include <memory>
#include <vector>

#include "formwork/constraint_support.h"
#include "formwork/energy_block.h"
#include "formwork/error.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace {

constexpr const char* kId = "energy.path_curvature";

using constraint::LocalVertices;
using constraint::NormalizeJacobian;
using constraint::PointStencil;
using Jacobian3 = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using JacobianRow = Eigen::Matrix<double, 1, Eigen::Dynamic>;

class PathCurvatureCost final : public constraint::VertexCostFunction {
 public:
  // `vector` selects the 3-residual form (target 0).
  PathCurvatureCost(int num_vertices, std::array<PointStencil, 3> points, double scale, double target, bool vector)
      : VertexCostFunction(num_vertices, vector ? 3 : 1),
        points_(points),
        scale_(scale),
        target_(target),
        vector_(vector) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int columns = 3 * static_cast<int>(parameter_block_sizes().size());
    const bool want = jacobians != nullptr;
    Eigen::Vector3d p[3];
    Jacobian3 d_p[3];
    for (int i = 0; i < 3; ++i) {
      p[i] = points_[i].Position(parameters);
      if (!want) continue;
      d_p[i] = Jacobian3::Zero(3, columns);
      for (int k = 0; k < points_[i].count; ++k) {
        d_p[i].middleCols<3>(3 * points_[i].local[k]) += points_[i].weight[k] * Eigen::Matrix3d::Identity();
      }
    }
    const Eigen::Vector3d e1 = p[1] - p[0], e2 = p[2] - p[1];
    const double l1 = e1.norm(), l2 = e2.norm();
    // A collapsed edge has no tangent: reject the step.
    if (!(l1 > 0) || !(l2 > 0) || !std::isfinite(l1 + l2)) return false;
    const Eigen::Vector3d u1 = e1 / l1, u2 = e2 / l2, d = u2 - u1;
    const double mean_length = 0.5 * (l1 + l2);
    if (vector_) {
      Eigen::Map<Eigen::Vector3d> vector_residual(residuals);
      vector_residual = scale_ * d / mean_length;
    } else {
      residuals[0] = scale_ * (d.norm() / mean_length - target_);
    }
    if (!want) return true;
    const Jacobian3 d_e1 = d_p[1] - d_p[0], d_e2 = d_p[2] - d_p[1];
    const Jacobian3 d_d = NormalizeJacobian(e2) * d_e2 - NormalizeJacobian(e1) * d_e1;
    const JacobianRow d_mean = 0.5 * (u1.transpose() * d_e1 + u2.transpose() * d_e2);
    if (vector_) {
      Scatter(scale_ * (d_d / mean_length - d * d_mean / (mean_length * mean_length)), jacobians);
    } else {
      const double chord = d.norm();
      JacobianRow d_kappa = JacobianRow::Zero(columns);
      if (chord > 0) d_kappa = (d / chord).transpose() * d_d / mean_length - chord / mean_length * d_mean / mean_length;
      Scatter(scale_ * d_kappa, jacobians);
    }
    return true;
  }

 private:
  std::array<PointStencil, 3> points_;
  double scale_;
  double target_;
  bool vector_;
};

class PathCurvatureEnergy final : public EnergyBlock {
 public:
  explicit PathCurvatureEnergy(double weight) : weight_(weight) {}

  int AddResiduals(const EnergyContext& context, ceres::Problem* problem) const override {
    constraint::CheckContext(kId, context, problem);
    std::vector<Term> terms = Prepare(context);
    const SurfacePath& path = *context.selection.path;
    const int n = static_cast<int>(path.points.size());
    const int num_interior = path.closed ? n : n - 2;
    const Eigen::VectorXd* per_point = context.selection.targets_per_element;
    if (per_point && per_point->size() != num_interior) {
      throw Error(kId, "targets_per_element has " + std::to_string(per_point->size()) +
                           " entries; give one curvature per interior path point (" +
                           std::to_string(num_interior) + ")");
    }
    if (per_point ? !per_point->allFinite() : !std::isfinite(context.selection.target)) {
      throw Error(kId, "the target curvature is not finite");
    }
    if (weight_ == 0) return 0;
    const double root_area = std::sqrt(constraint::ReferenceArea(kId, *context.reference));
    for (const Term& term : terms) {
      const double target =
          per_point ? (*per_point)[path.closed ? term.point : term.point - 1] : context.selection.target;
      const double scale = std::sqrt(weight_ * root_area * term.rest_mean_length * term.vertex_weight);
      problem->AddResidualBlock(new PathCurvatureCost(term.local.size(), term.stencil, scale, target, target == 0),
                                nullptr, term.local.Blocks(context.positions));
    }
    return static_cast<int>(terms.size());
  }

  /// The mean curvature of the path at context.positions, each interior point weighted by its
  /// reference lbar as in the energy: sum_j lbar_j kappa_j / sum_j lbar_j. NaN where an edge
  /// has collapsed.
  std::optional<double> Measure(const EnergyContext& context) const override {
    constraint::CheckGeometry(kId, context);
    double weighted = 0, total = 0;
    for (const Term& term : Prepare(context)) {
      const PathCurvatureCost cost(term.local.size(), term.stencil, 1.0, 0.0, false);
      weighted += term.rest_mean_length * constraint::EvaluateResiduals(cost, term.local.Blocks(context.positions))[0];
      total += term.rest_mean_length;
    }
    return weighted / total;
  }

 private:
  // One interior point's residual before its weight and target are known.
  struct Term {
    int point = 0;  // index in the path as given
    LocalVertices local;
    std::array<PointStencil, 3> stencil;
    double rest_mean_length = 0;
    double vertex_weight = 1;
  };

  static std::vector<Term> Prepare(const EnergyContext& context) {
    const SurfacePath* path = context.selection.path;
    if (!path) throw Error(kId, "no path in the selection");
    const int n = static_cast<int>(path->points.size());
    if (n < 3) throw Error(kId, "the path has " + std::to_string(n) + " points; a curvature needs at least 3");
    // The stencils and rest lengths read the reference mesh directly: a setup may hold many
    // path constraints (20 straightened lines in the fisheye case), and copying the mesh's
    // faces and positions for each was most of this set-up.
    const Mesh& rest = *context.reference;
    // Drop repeated points (e.g. where two shortest paths join): they have no tangent. Each kept
    // point remembers its index in the path for its target.
    std::vector<PointStencil> points;
    std::vector<int> original;
    for (int i = 0; i < n; ++i) {
      PointStencil stencil = constraint::MakeStencil(kId, rest, path->points[i], i, nullptr);
      if (!points.empty() && constraint::SameSurfacePoint(points.back(), stencil)) continue;
      points.push_back(stencil);
      original.push_back(i);
    }
    if (path->closed && points.size() > 1 && constraint::SameSurfacePoint(points.front(), points.back())) {
      points.pop_back();
      original.pop_back();
    }
    const int m = static_cast<int>(points.size());
    if (m < 3) throw Error(kId, "the path has fewer than 3 distinct points");
    std::vector<Term> terms;
    for (int j = path->closed ? 0 : 1; j < (path->closed ? m : m - 1); ++j) {
      Term term;
      term.point = original[j];
      term.stencil = {points[(j + m - 1) % m], points[j], points[(j + 1) % m]};
      term.rest_mean_length = 0.5 * ((term.stencil[1].Position(rest) - term.stencil[0].Position(rest)).norm() +
                                     (term.stencil[2].Position(rest) - term.stencil[1].Position(rest)).norm());
      if (!(term.rest_mean_length > 0)) {
        throw Error(kId, "path point " + std::to_string(original[j]) + " has zero-length edges on the reference mesh");
      }
      std::vector<int> vertices;
      std::vector<double> shares;
      for (PointStencil& p : term.stencil) {
        for (int k = 0; k < p.count; ++k) {
          p.local[k] = term.local.Add(p.vertex[k]);
          vertices.push_back(p.vertex[k]);
          shares.push_back(p.weight[k]);
        }
      }
      term.vertex_weight = constraint::MeanVertexWeight(context, vertices, shares);
      terms.push_back(std::move(term));
    }
    return terms;
  }

  double weight_;
};

void Register(PluginRegistrar& registrar) {
  EnergyBlockDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Path curvature";
  descriptor.description =
      "Curvature of the path itself (thesis Fig. 3.13, fandisk; Figs. 3.14, 3.15): at each "
      "interior point kappa = |e2^ - e1^| / lbar = 2 sin(theta/2) / lbar (theta the turning "
      "angle, lbar the mean of the two edge lengths), E = k sqrt(A_M) sum lbar (kappa' - "
      "kappahat)^2 as in eq. 3.18. Target 0 (straight) by default, from selection.target or one "
      "per interior point in targets_per_element; scale invariant.";
  ParameterSpec weight;
  weight.name = "weight";
  weight.type = ParameterType::kDouble;
  weight.default_value = 1.0;
  weight.minimum = 0.0;
  weight.unit = "";
  weight.tooltip = "Weight k of the path curvature constraint.";
  descriptor.parameters.push_back(weight);
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<EnergyBlock> {
    return std::make_unique<PathCurvatureEnergy>(GetDouble(values, "weight"));
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("energy_path_curvature", formwork::Register)
