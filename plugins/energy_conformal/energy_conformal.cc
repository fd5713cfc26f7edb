// SPDX-License-Identifier: MIT
// Plugin "energy_conformal": the conformal energy of thesis section 3.3, area weighted and
// normalized like (3.10),
//   E_conf_M = 1 / A_M * sum_f A_f E_conf_f,
// with E_conf_f in one of three forms: the incircle virtual subdivision (3.21, the default: six
// positive terms per face, fast Gauss-Newton convergence), the cotangent form (3.9) and the angle
// form (3.11). (3.21) and (3.9) are the same MIPS energy, 2 at the rest shape; (3.11) is a
// different energy, 0 at the rest shape. Optional per-vertex weights multiply each face's term
// by the mean of its three vertex weights. Scale invariant (3.3.3): the weights A_f / A_M sum to
// 1 and each E_conf_f is invariant under similarities of the reference or the deformed face.
#include <ceres/problem.h>

#include <cmath>
#include <memory>
#include <string>

#include "angle_cost.h"
#include "cotangent_cost.h"
#include "formwork/energy_block.h"
#include "formwork/energy_support.h"
#include "formwork/error.h"
#include "formwork/geometry.h"
#include "formwork/plugin_api.h"
#include "incircle_cost.h"
#include "reference_triangle.h"

namespace formwork {
namespace energy_conformal {
namespace {

constexpr const char* kId = "energy.conformal";

enum class Form { kIncircle, kCotangent, kAngle };

Form ParseForm(const std::string& name) {
  if (name == "incircle") return Form::kIncircle;
  if (name == "cotangent") return Form::kCotangent;
  if (name == "angle") return Form::kAngle;
  throw Error(kId, "parameter form: unknown form '" + name +
                       "' (expected incircle, cotangent or angle)");
}

class ConformalEnergy final : public EnergyBlock {
 public:
  ConformalEnergy(Form form, double weight) : form_(form), weight_(weight) {}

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
    const Positions rest = reference.positions();
    const FaceIndices faces = reference.faces();
    int added = 0;
    for (int f = 0; f < faces.rows(); ++f) {
      // A degenerate reference face has weight A_f / A_M = 0 and no defined angles.
      if (!(areas[f] > 0)) continue;
      const double vertex_weight = FaceVertexWeight(context, faces, f);
      if (vertex_weight == 0) continue;  // all three vertex weights 0: no energy on this face
      const ReferenceTriangle triangle = MakeReferenceTriangle(
          rest.row(faces(f, 0)).transpose(), rest.row(faces(f, 1)).transpose(),
          rest.row(faces(f, 2)).transpose());
      if (!(triangle.area > 0)) continue;
      const double face_weight = weight_ * vertex_weight * triangle.area / total_area;
      ceres::CostFunction* cost = nullptr;
      switch (form_) {
        case Form::kIncircle: cost = new IncircleCost(triangle, face_weight); break;
        case Form::kCotangent: cost = new CotangentCost(triangle, face_weight); break;
        case Form::kAngle: cost = new AngleCost(triangle, face_weight); break;
      }
      problem->AddResidualBlock(cost, nullptr, context.positions + 3 * faces(f, 0),
                                context.positions + 3 * faces(f, 1),
                                context.positions + 3 * faces(f, 2));
      ++added;
    }
    return added;
  }

 private:
  Form form_;
  double weight_;
};

void Register(PluginRegistrar& registrar) {
  EnergyBlockDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Conformal";
  descriptor.description =
      "Conformal (angle-preserving) energy k / A_M * sum_f A_f E_conf_f, area weighted like "
      "eq. 3.10. form = incircle (default): the virtual subdivision of eq. 3.21, six vector "
      "residuals per face whose squares sum to the MIPS energy (2 at the rest shape); "
      "cotangent: eq. 3.9, the same energy as one residual per face (slow for Gauss-Newton); "
      "angle: eq. 3.11, sum of squared inner-angle changes (0 at the rest shape). Per-vertex "
      "weights, if given, scale each face by the mean of its vertices' weights. Scale "
      "invariant; a step that collapses a triangle is rejected.";
  ParameterSpec form;
  form.name = "form";
  form.type = ParameterType::kString;
  form.default_value = std::string("incircle");
  form.unit = "";
  form.tooltip =
      "incircle (eq. 3.21, fast), cotangent (eq. 3.9, same energy) or angle (eq. 3.11).";
  form.choices = {"incircle", "cotangent", "angle"};
  descriptor.parameters.push_back(form);
  ParameterSpec weight;
  weight.name = "weight";
  weight.type = ParameterType::kDouble;
  weight.default_value = 1.0;
  weight.minimum = 0.0;
  weight.unit = "";
  weight.tooltip = "Weight k_conf of the conformal energy (3.14).";
  descriptor.parameters.push_back(weight);
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<EnergyBlock> {
    return std::make_unique<ConformalEnergy>(ParseForm(GetString(values, "form")),
                                             GetDouble(values, "weight"));
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace
}  // namespace energy_conformal
}  // namespace formwork

FORMWORK_PLUGIN("energy_conformal", formwork::energy_conformal::Register)
