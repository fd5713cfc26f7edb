// SPDX-License-Identifier: MIT
// Plugin "energy_length": the length constraint of thesis eq. (3.16),
//   E_length = k / l_D^2 * (l_D' - lhat_D)^2,
// with l_D the length of the path on the reference mesh, l_D' on the deformed mesh and lhat_D
// the target (selection.target, a length in the reference mesh's units).
//
// Structure: the energy is the square of one global quantity, so it is one scalar residual
// r = sqrt(k) (l' - lhat) / l over every vertex the path touches. Splitting it into
// per-segment residuals would change the energy (it would prescribe each segment's length,
// the "local" constraint the thesis contrasts with the global one in Fig. 3.5). The price is a
// dense block of J^T J over the path's vertices (3 per point at most), which the thesis accepts
// for paths because they cover a small part of the surface (Sec. 3.4, Fig. 3.9).
#include <ceres/problem.h>

#include <cmath>
#include <memory>

#include "formwork/constraint_support.h"
#include "formwork/energy_block.h"
#include "formwork/error.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace {

constexpr const char* kId = "energy.length";

using constraint::LocalVertices;
using constraint::PointStencil;

// r = scale (sum_s |p_b(s) - p_a(s)| - target), scale = sqrt(k) / l_ref. Each segment adds
// scale * w * (+-e^) to the columns of its points' vertices (A.2: d|e|/dv = +-e^).
class LengthCost final : public constraint::VertexCostFunction {
 public:
  LengthCost(int num_vertices, std::vector<std::pair<PointStencil, PointStencil>> segments,
             double scale, double target)
      : VertexCostFunction(num_vertices, 1),
        segments_(std::move(segments)),
        scale_(scale),
        target_(target) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int num_vertices = static_cast<int>(parameter_block_sizes().size());
    Eigen::MatrixXd jacobian;
    if (jacobians) jacobian = Eigen::MatrixXd::Zero(1, 3 * num_vertices);
    double length = 0;
    for (const auto& [a, b] : segments_) {
      const Eigen::Vector3d d = b.Position(parameters) - a.Position(parameters);
      const double l = d.norm();
      // A collapsed segment has no length gradient: reject the step rather than report one.
      if (!(l > 0) || !std::isfinite(l)) return false;
      length += l;
      if (!jacobians) continue;
      const Eigen::RowVector3d unit = d.transpose() / l;
      for (int k = 0; k < b.count; ++k) jacobian.block<1, 3>(0, 3 * b.local[k]) += b.weight[k] * unit;
      for (int k = 0; k < a.count; ++k) jacobian.block<1, 3>(0, 3 * a.local[k]) -= a.weight[k] * unit;
    }
    residuals[0] = scale_ * (length - target_);
    if (jacobians) Scatter(scale_ * jacobian, jacobians);
    return true;
  }

 private:
  std::vector<std::pair<PointStencil, PointStencil>> segments_;
  double scale_;
  double target_;
};

class LengthEnergy final : public EnergyBlock {
 public:
  explicit LengthEnergy(double weight) : weight_(weight) {}

  int AddResiduals(const EnergyContext& context, ceres::Problem* problem) const override {
    constraint::CheckContext(kId, context, problem);
    Segments path = Prepare(context);
    const double target = context.selection.target;
    if (!(target > 0) || !std::isfinite(target)) {
      throw Error(kId, "the target length must be positive and finite, got " + std::to_string(target));
    }
    if (weight_ == 0) return 0;
    // sqrt(k) / l_D makes r^2 = k (l' - lhat)^2 / l_D^2 (3.16): scaling the mesh and the target
    // by s leaves it unchanged (scale invariance, Sec. 3.3.3).
    const double scale = std::sqrt(weight_) / path.rest_length;
    problem->AddResidualBlock(new LengthCost(path.local.size(), std::move(path.segments), scale, target),
                              nullptr, path.local.Blocks(context.positions));
    return 1;
  }

  /// The path's length at context.positions.
  std::optional<double> Measure(const EnergyContext& context) const override {
    constraint::CheckGeometry(kId, context);
    const Segments path = Prepare(context);
    double length = 0;
    for (const auto& [a, b] : path.segments) {
      length += (b.PositionIn(context.positions) - a.PositionIn(context.positions)).norm();
    }
    return length;
  }

 private:
  struct Segments {
    LocalVertices local;
    std::vector<std::pair<PointStencil, PointStencil>> segments;
    double rest_length = 0;
  };

  // Checks the path and builds its segments' stencils over the deduplicated vertices.
  static Segments Prepare(const EnergyContext& context) {
    const SurfacePath* path = context.selection.path;
    if (!path) throw Error(kId, "no path in the selection");
    if (path->num_segments() < 1) {
      throw Error(kId, "the path has " + std::to_string(path->points.size()) +
                           " points; a length needs at least 2");
    }
    const FaceIndices faces = context.reference->faces();
    const Positions rest = context.reference->positions();
    Segments result;
    std::vector<PointStencil> points;
    for (size_t i = 0; i < path->points.size(); ++i) {
      points.push_back(constraint::MakeStencil(kId, faces, path->points[i], static_cast<int>(i), &result.local));
    }
    for (int s = 0; s < path->num_segments(); ++s) {
      const PointStencil& a = points[s];
      const PointStencil& b = points[(s + 1) % points.size()];
      // A repeated point (e.g. where two shortest paths join) is a segment of length zero in
      // every deformation: it adds nothing to the length and would only make Evaluate fail.
      if (constraint::SameSurfacePoint(a, b)) continue;
      result.rest_length += (b.Position(rest) - a.Position(rest)).norm();
      result.segments.emplace_back(a, b);
    }
    if (!(result.rest_length > 0)) throw Error(kId, "the path has zero length on the reference mesh");
    return result;
  }

  double weight_;
};

void Register(PluginRegistrar& registrar) {
  EnergyBlockDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Path length";
  descriptor.description =
      "Length constraint of a surface path (thesis eq. 3.16): k / l^2 * (l' - lhat)^2, with l "
      "the path's length on the reference mesh, l' on the deformed mesh and lhat the target "
      "length (selection.target). One global residual over the path's vertices; scale "
      "invariant. Per-vertex weights do not apply (the length is one global quantity).";
  ParameterSpec weight;
  weight.name = "weight";
  weight.type = ParameterType::kDouble;
  weight.default_value = 1.0;
  weight.minimum = 0.0;
  weight.unit = "";
  weight.tooltip = "Weight k of the length constraint; 1 balances it against unit-weight "
                   "preservation energies.";
  descriptor.parameters.push_back(weight);
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<EnergyBlock> {
    return std::make_unique<LengthEnergy>(GetDouble(values, "weight"));
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("energy_length", formwork::Register)
