// SPDX-License-Identifier: MIT
// Plugin "energy_area": the global area constraint of thesis eq. (3.15),
//   E_area = k / A_P^2 * (A_P' - Ahat_P)^2,
// with A_P the area of the patch (selection.faces) on the reference mesh, A_P' on the deformed
// mesh and Ahat_P the target (selection.target, an area in the reference mesh's units squared).
//
// Structure: like the length, the energy is the square of one global quantity, so it is one
// scalar residual over all vertices of the patch. That is what gives the global constraint its
// freedom over per-triangle targets (Fig. 3.5); the cost is a dense J^T J block over the
// patch's vertices, which the thesis names as the memory limit of large area constraints
// (Sec. 3.4). Per-face targets are energy.triangle_metric.
#include <ceres/problem.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "formwork/constraint_support.h"
#include "formwork/energy_block.h"
#include "formwork/error.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace {

constexpr const char* kId = "energy.area";

using constraint::LocalVertices;

// r = scale (sum_f A_f' - target), scale = sqrt(k) / A_P, with the face-area gradient of
// (A.1): dA_f/dv1 = 1/2 n^ x e23 (cyclically for v2, v3).
class AreaCost final : public constraint::VertexCostFunction {
 public:
  AreaCost(int num_vertices, std::vector<std::array<int, 3>> triangles, double scale, double target)
      : VertexCostFunction(num_vertices, 1),
        triangles_(std::move(triangles)),
        scale_(scale),
        target_(target) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int num_vertices = static_cast<int>(parameter_block_sizes().size());
    Eigen::MatrixXd jacobian;
    if (jacobians) jacobian = Eigen::MatrixXd::Zero(1, 3 * num_vertices);
    double area = 0;
    for (const std::array<int, 3>& t : triangles_) {
      const Eigen::Vector3d v[3] = {Eigen::Vector3d(parameters[t[0]]), Eigen::Vector3d(parameters[t[1]]),
                                    Eigen::Vector3d(parameters[t[2]])};
      const Eigen::Vector3d cross = (v[1] - v[0]).cross(v[2] - v[0]);
      const double twice_area = cross.norm();
      // A collapsed triangle has no normal, so no area gradient: reject the step.
      if (!(twice_area > 0) || !std::isfinite(twice_area)) return false;
      area += 0.5 * twice_area;
      if (!jacobians) continue;
      const Eigen::Vector3d normal = cross / twice_area;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d opposite = v[(k + 2) % 3] - v[(k + 1) % 3];  // e_23 for vertex 1
        jacobian.block<1, 3>(0, 3 * t[k]) += 0.5 * normal.cross(opposite).transpose();
      }
    }
    residuals[0] = scale_ * (area - target_);
    if (jacobians) Scatter(scale_ * jacobian, jacobians);
    return true;
  }

 private:
  std::vector<std::array<int, 3>> triangles_;  // local vertex indices
  double scale_;
  double target_;
};

class AreaEnergy final : public EnergyBlock {
 public:
  explicit AreaEnergy(double weight) : weight_(weight) {}

  int AddResiduals(const EnergyContext& context, ceres::Problem* problem) const override {
    constraint::CheckContext(kId, context, problem);
    Patch patch = Prepare(context);
    const double target = context.selection.target;
    if (!(target > 0) || !std::isfinite(target)) {
      throw Error(kId, "the target area must be positive and finite, got " + std::to_string(target));
    }
    if (weight_ == 0) return 0;
    // sqrt(k) / A_P makes r^2 = k (A' - Ahat)^2 / A_P^2 (3.15): scaling the mesh by s and the
    // target by s^2 leaves it unchanged (Sec. 3.3.3).
    const double scale = std::sqrt(weight_) / patch.rest_area;
    problem->AddResidualBlock(new AreaCost(patch.local.size(), std::move(patch.triangles), scale, target),
                              nullptr, patch.local.Blocks(context.positions));
    return 1;
  }

  /// The patch's area at context.positions.
  std::optional<double> Measure(const EnergyContext& context) const override {
    constraint::CheckGeometry(kId, context);
    const Patch patch = Prepare(context);
    const FaceIndices faces = context.reference->faces();
    const double* x = context.positions;
    double area = 0;
    for (int f : *context.selection.faces) {
      const Eigen::Vector3d a(x + 3 * faces(f, 0)), b(x + 3 * faces(f, 1)), c(x + 3 * faces(f, 2));
      area += 0.5 * (b - a).cross(c - a).norm();
    }
    return area;
  }

 private:
  struct Patch {
    LocalVertices local;
    std::vector<std::array<int, 3>> triangles;  // local vertex indices
    double rest_area = 0;
  };

  // Checks the patch (faces in range, none twice, none of zero reference area) and numbers its
  // vertices.
  static Patch Prepare(const EnergyContext& context) {
    const std::vector<int>* selected = context.selection.faces;
    if (!selected || selected->empty()) throw Error(kId, "no faces in the selection");
    const FaceIndices faces = context.reference->faces();
    const Positions rest = context.reference->positions();
    std::vector<int> sorted = *selected;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      throw Error(kId, "the patch lists a face twice; its area would count twice");
    }
    Patch patch;
    for (int f : *selected) {
      if (f < 0 || f >= faces.rows()) {
        throw Error(kId, "patch face " + std::to_string(f) + " outside [0, " +
                             std::to_string(faces.rows()) + ")");
      }
      const Eigen::Vector3d a = rest.row(faces(f, 0)), b = rest.row(faces(f, 1)), c = rest.row(faces(f, 2));
      const double area = 0.5 * (b - a).cross(c - a).norm();
      if (!(area > 0)) {
        throw Error(kId, "patch face " + std::to_string(f) + " has zero area on the reference mesh");
      }
      patch.rest_area += area;
      patch.triangles.push_back({patch.local.Add(faces(f, 0)), patch.local.Add(faces(f, 1)), patch.local.Add(faces(f, 2))});
    }
    return patch;
  }

  double weight_;
};

void Register(PluginRegistrar& registrar) {
  EnergyBlockDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Patch area";
  descriptor.description =
      "Global area constraint of a face patch (thesis eq. 3.15): k / A^2 * (A' - Ahat)^2, with "
      "A the patch's area on the reference mesh, A' on the deformed mesh and Ahat the target "
      "area (selection.target). One global residual over the patch's vertices; scale "
      "invariant. Per-vertex weights do not apply (the area is one global quantity).";
  ParameterSpec weight;
  weight.name = "weight";
  weight.type = ParameterType::kDouble;
  weight.default_value = 1.0;
  weight.minimum = 0.0;
  weight.unit = "";
  weight.tooltip = "Weight k of the area constraint; 1 balances it against unit-weight "
                   "preservation energies.";
  descriptor.parameters.push_back(weight);
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<EnergyBlock> {
    return std::make_unique<AreaEnergy>(GetDouble(values, "weight"));
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("energy_area", formwork::Register)
