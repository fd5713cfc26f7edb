// SPDX-License-Identifier: MIT
// Plugin "energy_curvature": the principal-curvature preservation energy of thesis eq. (3.12),
//   E_pc = sum_i A_vi [(kappa'_1,i - kappa_1,i)^2 + (kappa'_2,i - kappa_2,i)^2],
// with the curvatures from the Cohen-Steiner-Morvan tensor (3.13) over the barycentric region
// or a larger union of barycentric regions, and the analytic derivatives of Appendix A.1.2.
#include <ceres/cost_function.h>
#include <ceres/problem.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "formwork/curvature_tensor.h"
#include "formwork/energy_block.h"
#include "formwork/error.h"
#include "formwork/geometry.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace {

constexpr const char* kId = "energy.curvature";

// Residual of vertex i: r = sqrt(k w_i A_vi) (kappa'_1 - kappa_1, kappa'_2 - kappa_2), so |r|^2 is
// vertex i's term of k E_pc. Parameter blocks: the stencil's vertices (unique, 3 doubles each),
// the closed one-ring at the barycentric scale.
//
// Each residual computes its own face normals, areas and dihedral angles (each dihedral angle
// is evaluated by both endpoints of its edge, each face area by its three vertices) instead of
// sharing them through a ceres::EvaluationCallback: a Problem has one callback, fixed in its
// Options when the solver constructs it, which an energy block adding residuals to a given
// Problem cannot install; and GradientChecker and Problem::Evaluate call cost functions without
// the callback, so a shared cache would be stale exactly where derivatives are checked. The
// local evaluation is also free of shared state, so Ceres may evaluate residuals in parallel.
class CurvatureCost final : public ceres::CostFunction {
 public:
  CurvatureCost(CurvatureStencil stencil, const Eigen::Vector2d& target, double scale,
                UmbilicDerivative umbilic)
      : stencil_(std::move(stencil)), target_(target), scale_(scale), umbilic_(umbilic) {
    set_num_residuals(2);
    for (size_t i = 0; i < stencil_.vertices.size(); ++i) {
      mutable_parameter_block_sizes()->push_back(3);
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    CurvatureTensorValue value;
    EvaluateCurvatureTensor(stencil_, parameters, jacobians != nullptr, &value);
    const PrincipalCurvatures pc = SelectPrincipalCurvatures(value.tensor, value.normal);
    residuals[0] = scale_ * (pc.kappa1 - target_[0]);
    residuals[1] = scale_ * (pc.kappa2 - target_[1]);
    // Non-finite input (a solver probing a wild step) is reported as a failed evaluation, which
    // makes Ceres reject the step instead of propagating NaN.
    if (!std::isfinite(residuals[0]) || !std::isfinite(residuals[1])) return false;
    if (!jacobians) return true;
    const int blocks = static_cast<int>(stencil_.vertices.size());
    for (int l = 0; l < blocks; ++l) {
      if (!jacobians[l]) continue;  // a constant (fixed) vertex block
      double* jacobian = jacobians[l];  // 2 x 3 row-major
      for (int c = 0; c < 3; ++c) {
        const Eigen::Vector2d d =
            PrincipalCurvatureDerivative(pc, value.derivatives[3 * l + c], umbilic_);
        jacobian[c] = scale_ * d[0];
        jacobian[3 + c] = scale_ * d[1];
      }
    }
    return true;
  }

 private:
  CurvatureStencil stencil_;
  Eigen::Vector2d target_;
  double scale_;
  UmbilicDerivative umbilic_;
};

class CurvatureEnergy final : public EnergyBlock {
 public:
  CurvatureEnergy(double weight, double scale, UmbilicDerivative umbilic)
      : weight_(weight), scale_(scale), umbilic_(umbilic) {}

  int AddResiduals(const EnergyContext& context, ceres::Problem* problem) const override {
    if (!context.reference) throw Error(kId, "no reference mesh in the energy context");
    if (!context.positions) throw Error(kId, "no deformed positions in the energy context");
    if (!problem) throw Error(kId, "no ceres::Problem to add residuals to");
    const Mesh& reference = *context.reference;
    const int n = reference.num_vertices();
    const Eigen::VectorXd* given = context.selection.targets_per_element;
    if (given && given->size() != 2 * n) {
      throw Error(kId, "curvature targets need 2 values per vertex (kappa1, kappa2 interleaved), "
                       "got " + std::to_string(given->size()) + " for " + std::to_string(n) +
                       " vertices");
    }
    if (context.vertex_weights && context.vertex_weights->size() != n) {
      throw Error(kId, "vertex weights have " + std::to_string(context.vertex_weights->size()) +
                           " entries for " + std::to_string(n) + " vertices");
    }
    if (weight_ == 0) return 0;  // a zero weight contributes nothing; skip the blocks entirely

    // B is chosen on the reference mesh and held fixed during the solve (A.1.2 differentiates
    // with a fixed B). The radius is in units of the reference's mean edge length, so it scales
    // with the mesh and the energy stays scale invariant.
    const double radius = scale_ * AverageEdgeLength(reference);
    const std::vector<std::vector<int>> regions = CurvatureRegions(reference, radius);
    // Targets: the reference's own curvatures at the same scale (preservation, zero energy at
    // the identity), or the given kappa-hat of curvature-domain processing (3.6).
    PrincipalCurvatureField rest;
    if (!given) {
      CurvatureOptions options;
      options.radius = radius;
      rest = EstimatePrincipalCurvatures(reference, options);
    }
    // A_vi of eq. (3.12) is the reference's barycentric area. E_pc needs no global
    // normalization for scale invariance: A_vi scales by s^2 and (kappa' - kappa)^2 by s^-2.
    const Eigen::VectorXd areas = BarycentricVertexAreas(reference);
    int added = 0;
    for (int v = 0; v < n; ++v) {
      const double vertex_weight = context.vertex_weights ? (*context.vertex_weights)[v] : 1.0;
      const double w = weight_ * vertex_weight * areas[v];
      // Isolated vertices (A_v = 0) and zero-weight vertices carry no energy. Boundary vertices
      // keep their term: their tensors miss the boundary edges' creases (beta = 0 there), but
      // they are the same smooth function of the positions on both meshes, so preserving them
      // is meaningful and the energy is still zero at the identity.
      if (!(w > 0)) continue;
      CurvatureStencil stencil = BuildCurvatureStencil(reference, v, regions[v]);
      const Eigen::Vector2d target =
          given ? Eigen::Vector2d((*given)[2 * v], (*given)[2 * v + 1])
                : Eigen::Vector2d(rest.kappa1[v], rest.kappa2[v]);
      std::vector<double*> blocks;
      blocks.reserve(stencil.vertices.size());
      for (int g : stencil.vertices) blocks.push_back(context.positions + 3 * g);
      problem->AddResidualBlock(new CurvatureCost(std::move(stencil), target, std::sqrt(w), umbilic_),
                                nullptr, blocks);
      ++added;
    }
    return added;
  }

 private:
  double weight_;
  double scale_;
  UmbilicDerivative umbilic_;
};

void Register(PluginRegistrar& registrar) {
  EnergyBlockDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Principal curvature preservation";
  descriptor.description =
      "Principal-curvature preservation (thesis eq. 3.12): k sum_i A_vi [(kappa'_1 - kappa_1)^2 + "
      "(kappa'_2 - kappa_2)^2], curvatures from the Cohen-Steiner-Morvan tensor (3.13) over the "
      "barycentric region (scale 0) or the union of barycentric regions within scale x the mean "
      "edge length; targets are the reference's curvatures at that scale or given per-vertex "
      "targets. Analytic derivatives by the three cases of Appendix A.1.2. Scale invariant.";
  ParameterSpec weight;
  weight.name = "weight";
  weight.type = ParameterType::kDouble;
  weight.default_value = 1.0;
  weight.minimum = 0.0;
  weight.unit = "";
  weight.tooltip = "Weight k_pc of the curvature energy in the combined surface energy (eq. 3.14).";
  descriptor.parameters.push_back(weight);
  ParameterSpec scale;
  scale.name = "scale";
  scale.type = ParameterType::kDouble;
  scale.default_value = 0.0;
  scale.minimum = 0.0;
  scale.unit = "mean edge lengths";
  scale.tooltip = "Radius of the curvature region B in mean edge lengths of the reference; 0 is "
                  "the barycentric region, the smallest scale (thesis 3.3.1).";
  descriptor.parameters.push_back(scale);
  ParameterSpec umbilic;
  umbilic.name = "umbilic_derivative";
  umbilic.type = ParameterType::kString;
  umbilic.default_value = std::string("tangent_average");
  umbilic.unit = "";
  umbilic.tooltip = "Derivative at umbilic points (A.1.2 case 3): \"tangent_average\" averages the "
                    "two tangent eigenvalue derivatives, \"mean_curvature\" uses dH (eq. A.6).";
  descriptor.parameters.push_back(umbilic);
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<EnergyBlock> {
    const std::string& mode = GetString(values, "umbilic_derivative");
    UmbilicDerivative umbilic;
    if (mode == "tangent_average") {
      umbilic = UmbilicDerivative::kTangentAverage;
    } else if (mode == "mean_curvature") {
      umbilic = UmbilicDerivative::kMeanCurvature;
    } else {
      throw Error(kId, "umbilic_derivative must be \"tangent_average\" or \"mean_curvature\", got \"" +
                           mode + "\"");
    }
    return std::make_unique<CurvatureEnergy>(GetDouble(values, "weight"),
                                             GetDouble(values, "scale"), umbilic);
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("energy_curvature", formwork::Register)
