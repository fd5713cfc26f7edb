// SPDX-License-Identifier: MIT
// Plugin "energy_position": the soft position energy of thesis eq. (3.19),
//   E_pos = k / A_M^2 * sum_i A_vi |v'_i - vhat_i|^2,
// with A_vi the barycentric vertex area and A_M the total area of the reference mesh. It keeps
// the rigid-motion-invariant surface energies from drifting and pulls vertices towards targets.
#include <ceres/problem.h>
#include <ceres/sized_cost_function.h>

#include <cmath>
#include <memory>

#include "formwork/energy_block.h"
#include "formwork/error.h"
#include "formwork/geometry.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace {

constexpr const char* kId = "energy.position";

// Residual r = s (v' - vhat) with s = sqrt(k A_vi) / A_M, so |r|^2 is vertex i's share of
// k E_pos. Linear in v', so the Jacobian is s I (row-major 3 x 3).
class PositionCost final : public ceres::SizedCostFunction<3, 3> {
 public:
  PositionCost(double scale, const Eigen::Vector3d& target) : scale_(scale), target_(target) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* v = parameters[0];
    for (int k = 0; k < 3; ++k) residuals[k] = scale_ * (v[k] - target_[k]);
    if (jacobians && jacobians[0]) {
      double* jacobian = jacobians[0];
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) jacobian[3 * row + col] = row == col ? scale_ : 0.0;
      }
    }
    return true;
  }

 private:
  double scale_;
  Eigen::Vector3d target_;
};

class PositionEnergy final : public EnergyBlock {
 public:
  explicit PositionEnergy(double weight) : weight_(weight) {}

  int AddResiduals(const EnergyContext& context, ceres::Problem* problem) const override {
    if (!context.reference) throw Error(kId, "no reference mesh in the energy context");
    if (!context.positions) throw Error(kId, "no deformed positions in the energy context");
    if (!problem) throw Error(kId, "no ceres::Problem to add residuals to");
    const Mesh& reference = *context.reference;
    // Areas come from the reference mesh and stay fixed during the solve: the normalization
    // by A_M^2 (with |v' - vhat|^2 of unit length^2 and A_vi of length^2) makes E_pos
    // invariant under global scaling, as the thesis requires of every energy.
    const Eigen::VectorXd areas = BarycentricVertexAreas(reference);
    const double total_area = areas.sum();
    if (!(total_area > 0) || !std::isfinite(total_area)) {
      throw Error(kId, "the reference mesh has no area (total barycentric area " +
                           std::to_string(total_area) + ")");
    }
    if (weight_ == 0) return 0;  // a zero weight contributes nothing; skip the blocks entirely
    const Positions rest = reference.positions();
    // A soft position constraint acts on its selected vertices; the global k_pos on all.
    std::vector<int> all;
    const std::vector<int>* vertices = context.selection.vertices;
    if (vertices == nullptr) {
      all.resize(reference.num_vertices());
      for (int i = 0; i < reference.num_vertices(); ++i) all[i] = i;
      vertices = &all;
    }
    int added = 0;
    for (int i : *vertices) {
      if (i < 0 || i >= reference.num_vertices()) {
        throw Error(kId, "selected vertex " + std::to_string(i) + " is out of range");
      }
      // Isolated vertices (area 0) carry no energy; a zero residual would only cost time.
      if (!(areas[i] > 0)) continue;
      const Eigen::Vector3d target =
          context.targets ? Eigen::Vector3d(context.targets + 3 * i) : Eigen::Vector3d(rest.row(i));
      const double scale = std::sqrt(weight_ * areas[i]) / total_area;
      problem->AddResidualBlock(new PositionCost(scale, target), nullptr, context.positions + 3 * i);
      ++added;
    }
    return added;
  }

 private:
  double weight_;
};

void Register(PluginRegistrar& registrar) {
  EnergyBlockDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Soft position";
  descriptor.description =
      "Soft position constraints (thesis eq. 3.19): k / A_M^2 * sum_i A_vi |v'_i - vhat_i|^2, "
      "with A_vi the barycentric vertex area and A_M the total area of the reference mesh. "
      "Targets vhat are the given targets or the reference positions; acts on the selected "
      "vertices if a selection is given, else on all; scale invariant.";
  ParameterSpec weight;
  weight.name = "weight";
  weight.type = ParameterType::kDouble;
  weight.default_value = 0.001;
  weight.minimum = 0.0;
  weight.unit = "";
  weight.tooltip =
      "Weight k of the soft position energy; the thesis uses 0.001 to fix the rigid motion.";
  descriptor.parameters.push_back(weight);
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<EnergyBlock> {
    return std::make_unique<PositionEnergy>(GetDouble(values, "weight"));
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("energy_position", formwork::Register)
