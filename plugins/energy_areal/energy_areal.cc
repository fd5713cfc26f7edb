// SPDX-License-Identifier: MIT
// Plugin "energy_areal": the areal (area-preservation) energy of thesis eqs. (3.8) and (3.10),
//   E_areal_M = 1 / A_M * sum_f A_f (A_f / A'_f + A'_f / A_f),
// one residual per face with A_f and A_M from the reference mesh (optional per-vertex weights
// multiply each face's term by the mean of its three vertex weights). Scale invariant (3.3.3): the
// face weights A_f / A_M sum to 1 and each E_areal_f depends only on the ratio A'_f / A_f.
#include <ceres/problem.h>

#include <cmath>
#include <memory>
#include <string>

#include "areal_cost.h"
#include "formwork/energy_block.h"
#include "formwork/energy_support.h"
#include "formwork/error.h"
#include "formwork/geometry.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace energy_areal {
namespace {

constexpr const char* kId = "energy.areal";

class ArealEnergy final : public EnergyBlock {
 public:
  explicit ArealEnergy(double weight) : weight_(weight) {}

  int AddResiduals(const EnergyContext& context, ceres::Problem* problem) const override {
    if (!context.reference) throw Error(kId, "no reference mesh in the energy context");
    if (!context.positions) throw Error(kId, "no deformed positions in the energy context");
    if (!problem) throw Error(kId, "no ceres::Problem to add residuals to");
    const Mesh& reference = *context.reference;
    const Eigen::VectorXd areas = FaceAreas(reference);
    const double total_area = areas.sum();
    if (!(total_area > 0) || !std::isfinite(total_area)) {
      throw Error(kId, "the reference mesh has no area (total face area " +
                           std::to_string(total_area) + ")");
    }
    CheckVertexWeights(kId, context, reference.num_vertices());
    if (weight_ == 0) return 0;  // a zero weight contributes nothing; skip the blocks entirely
    const FaceIndices faces = reference.faces();
    int added = 0;
    for (int f = 0; f < faces.rows(); ++f) {
      // A face of zero reference area has weight A_f / A_M = 0 in (3.10) and no defined ratio.
      if (!(areas[f] > 0)) continue;
      const double face_weight =
          weight_ * FaceVertexWeight(context, faces, f) * areas[f] / total_area;
      if (face_weight == 0) continue;  // all three vertex weights 0: no energy on this face
      const double scale = std::sqrt(face_weight);
      problem->AddResidualBlock(new ArealCost(areas[f], scale), nullptr,
                                context.positions + 3 * faces(f, 0),
                                context.positions + 3 * faces(f, 1),
                                context.positions + 3 * faces(f, 2));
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
  descriptor.label = "Areal";
  descriptor.description =
      "Area preservation (thesis eqs. 3.8 and 3.10): k / A_M * sum_f A_f (A_f/A'_f + A'_f/A_f), "
      "A_f and A_M from the reference mesh. Each face adds the residual "
      "sqrt(k A_f / A_M) (sqrt(A'_f/A_f) - sqrt(A_f/A'_f)), whose square is its share of the "
      "energy minus the minimum 2k; zero at the rest shape. Per-vertex weights, if given, scale "
      "each face by the mean of its vertices' weights. Scale invariant; a step that collapses a "
      "triangle (A' -> 0) is rejected.";
  ParameterSpec weight;
  weight.name = "weight";
  weight.type = ParameterType::kDouble;
  weight.default_value = 1.0;
  weight.minimum = 0.0;
  weight.unit = "";
  weight.tooltip = "Weight k_areal of the areal energy (3.14).";
  descriptor.parameters.push_back(weight);
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<EnergyBlock> {
    return std::make_unique<ArealEnergy>(GetDouble(values, "weight"));
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace
}  // namespace energy_areal
}  // namespace formwork

FORMWORK_PLUGIN("energy_areal", formwork::energy_areal::Register)
