// SPDX-License-Identifier: MIT
// Test-only plugin module "fake_scaled_jacobian": the energy block test.scaled_jacobian, edge
// length preservation r_e = |p_a - p_b| - |P_a - P_b| whose Jacobian is multiplied by the
// parameter jacobian_scale (default 1.1, a wrong Jacobian; 1 is the correct one), for the tests
// of formwork.check_derivatives.
#include <ceres/problem.h>
#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include <memory>

#include "formwork/energy_block.h"
#include "formwork/plugin_api.h"

namespace {

class EdgeCost final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  EdgeCost(double rest, double jacobian_scale) : rest_(rest), jacobian_scale_(jacobian_scale) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> a(parameters[0]), b(parameters[1]);
    const Eigen::Vector3d d = a - b;
    const double length = d.norm();
    if (!(length > 0)) return false;
    residuals[0] = length - rest_;
    if (jacobians) {
      const Eigen::Vector3d g = jacobian_scale_ * d / length;
      if (jacobians[0]) Eigen::Map<Eigen::Vector3d>{jacobians[0]} = g;
      if (jacobians[1]) Eigen::Map<Eigen::Vector3d>{jacobians[1]} = -g;
    }
    return true;
  }

 private:
  double rest_, jacobian_scale_;
};

class ScaledJacobianEnergy final : public formwork::EnergyBlock {
 public:
  explicit ScaledJacobianEnergy(double jacobian_scale) : jacobian_scale_(jacobian_scale) {}
  int AddResiduals(const formwork::EnergyContext& context, ceres::Problem* problem) const override {
    const formwork::Positions p = context.reference->positions();
    const formwork::FaceIndices faces = context.reference->faces();
    int added = 0;
    for (int f = 0; f < faces.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const int a = faces(f, k), b = faces(f, (k + 1) % 3);
        if (a > b) continue;  // each edge of a closed mesh once
        problem->AddResidualBlock(new EdgeCost((p.row(a) - p.row(b)).norm(), jacobian_scale_), nullptr,
                                  context.positions + 3 * a, context.positions + 3 * b);
        ++added;
      }
    }
    return added;
  }

 private:
  double jacobian_scale_;
};

void Register(formwork::PluginRegistrar& registrar) {
  formwork::EnergyBlockDescriptor descriptor;
  descriptor.id = "test.scaled_jacobian";
  descriptor.label = "Scaled Jacobian (test)";
  descriptor.description = "Edge length preservation with its Jacobian scaled by jacobian_scale.";
  formwork::ParameterSpec scale;
  scale.name = "jacobian_scale";
  scale.default_value = 1.1;
  scale.tooltip = "Factor on the analytic Jacobian; 1 is correct.";
  descriptor.parameters.push_back(scale);
  descriptor.create = [](const formwork::ParameterValues& values) -> std::unique_ptr<formwork::EnergyBlock> {
    return std::make_unique<ScaledJacobianEnergy>(formwork::GetDouble(values, "jacobian_scale"));
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace

FORMWORK_PLUGIN("fake_scaled_jacobian", Register)
