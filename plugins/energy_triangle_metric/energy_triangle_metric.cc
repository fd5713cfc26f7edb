// SPDX-License-Identifier: MIT
// Plugin "energy_triangle_metric": per-triangle metric targets, the "local" constraints of
// thesis Sec. 3.3.2 ("specifying target values for each triangle in Equations 3.8 and 3.9"),
// shown in Fig. 3.18 (every angle 60 degrees, areas preserved) and contrasted with the global
// area constraint in Fig. 3.5. For each selected face f with reference area A_f,
//   E = k / A_M sum_f w_f A_f [ k_angle sum_u (alpha_u' - alphahat_u)^2                (3.11)
//                             + k_area (sqrt(A_f'/Ahat_f) - sqrt(Ahat_f/A_f'))^2 ],   (3.8)
// weighted as the total metric energies are (3.10), with A_M the reference mesh's area and w_f
// the mean of the face's per-vertex weights (1 without). The angle term is the angle form of
// the conformal energy (3.11) with targets in place of the original angles (a least-squares
// form as it stands, with the exact angle gradients of A.3); the area term is the areal energy
// (3.8) with the target in place of A_f, minus its minimum 2: A/A' + A'/A = 2 +
// (sqrt(A'/A) - sqrt(A/A'))^2. Both are dimensionless and the weights A_f / A_M sum to at most
// 1, so the energy is scale invariant (3.3.3) when the area targets scale with the mesh.
//
// Targets: selection.targets_per_element holds 4 values per selected face (selection.faces,
// or every face in order if null): alphahat_0, alphahat_1, alphahat_2 (radians, at the face's
// vertices in Mesh::faces() order; all three or none) and Ahat (reference units squared).
// NaN means "no target" for that face's angles (all three NaN) or area, so the same layout
// gives angles only, areas only, or both. Measure() keeps the default (no value): there is no
// single quantity to scale by a factor or to report.
#include <ceres/problem.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "formwork/constraint_support.h"
#include "formwork/energy_block.h"
#include "formwork/error.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace {

constexpr const char* kId = "energy.triangle_metric";

class TriangleMetricCost final : public constraint::VertexCostFunction {
 public:
  TriangleMetricCost(bool angles, const Eigen::Vector3d& target_angles, double angle_scale, bool area,
                     double target_area, double area_scale)
      : VertexCostFunction(3, (angles ? 3 : 0) + (area ? 1 : 0)),
        angles_(angles),
        target_angles_(target_angles),
        angle_scale_(angle_scale),
        area_(area),
        target_area_(target_area),
        area_scale_(area_scale) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Vector3d x[3] = {Eigen::Vector3d(parameters[0]), Eigen::Vector3d(parameters[1]),
                                  Eigen::Vector3d(parameters[2])};
    const Eigen::Vector3d cross = (x[1] - x[0]).cross(x[2] - x[0]);
    const double twice_area = cross.norm();
    // A collapsed triangle has no angles and an infinite areal energy: reject the step.
    if (!(twice_area > 0) || !std::isfinite(twice_area)) return false;
    const Eigen::Vector3d normal = cross / twice_area;
    Eigen::MatrixXd jacobian;
    if (jacobians) jacobian = Eigen::MatrixXd::Zero(num_residuals(), 9);
    int row = 0;
    if (angles_) {
      for (int k = 0; k < 3; ++k) {
        const int i = k, j = (k + 1) % 3, l = (k + 2) % 3;
        const Eigen::Vector3d e12 = x[j] - x[i];  // thesis Fig. A.1: from the corner to the next
        const Eigen::Vector3d e31 = x[i] - x[l];  // and from the previous to the corner
        const Eigen::Vector3d to_previous = -e31;
        const double angle = std::atan2(e12.cross(to_previous).norm(), e12.dot(to_previous));
        residuals[row] = angle_scale_ * (angle - target_angles_[k]);
        if (jacobians) {
          // (A.3): d alpha / d v2 = e12 x n / |e12|^2, d alpha / d v3 = e31 x n / |e31|^2,
          // d alpha / d v1 = minus their sum.
          const Eigen::Vector3d d_next = e12.cross(normal) / e12.squaredNorm();
          const Eigen::Vector3d d_previous = e31.cross(normal) / e31.squaredNorm();
          jacobian.block<1, 3>(row, 3 * j) = angle_scale_ * d_next.transpose();
          jacobian.block<1, 3>(row, 3 * l) = angle_scale_ * d_previous.transpose();
          jacobian.block<1, 3>(row, 3 * i) = -angle_scale_ * (d_next + d_previous).transpose();
        }
        ++row;
      }
    }
    if (area_) {
      const double ratio = 0.5 * twice_area / target_area_;
      const double root = std::sqrt(ratio);
      residuals[row] = area_scale_ * (root - 1 / root);
      if (jacobians) {
        // dr/dA' = (ratio^-1/2 + ratio^-3/2) / (2 Ahat); dA'/dv1 = 1/2 n x e23 (A.1).
        const double d_area = area_scale_ * (1 / root + 1 / (root * ratio)) / (2 * target_area_);
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d opposite = x[(k + 2) % 3] - x[(k + 1) % 3];
          jacobian.block<1, 3>(row, 3 * k) = d_area * 0.5 * normal.cross(opposite).transpose();
        }
      }
    }
    if (jacobians) Scatter(jacobian, jacobians);
    return true;
  }

 private:
  bool angles_;
  Eigen::Vector3d target_angles_;
  double angle_scale_;
  bool area_;
  double target_area_;
  double area_scale_;
};

class TriangleMetricEnergy final : public EnergyBlock {
 public:
  TriangleMetricEnergy(double weight, double angle_weight, double area_weight)
      : weight_(weight), angle_weight_(angle_weight), area_weight_(area_weight) {}

  int AddResiduals(const EnergyContext& context, ceres::Problem* problem) const override {
    constraint::CheckContext(kId, context, problem);
    const Mesh& reference = *context.reference;
    const FaceIndices faces = reference.faces();
    const Positions rest = reference.positions();
    std::vector<int> selected;
    if (context.selection.faces) {
      selected = *context.selection.faces;
    } else {
      for (int f = 0; f < faces.rows(); ++f) selected.push_back(f);
    }
    if (selected.empty()) throw Error(kId, "no faces in the selection");
    std::vector<int> sorted = selected;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      throw Error(kId, "the selection lists a face twice");
    }
    const Eigen::VectorXd* targets = context.selection.targets_per_element;
    if (!targets) throw Error(kId, "no targets_per_element (4 per face: three angles and the area)");
    if (targets->size() != 4 * static_cast<Eigen::Index>(selected.size())) {
      throw Error(kId, "targets_per_element has " + std::to_string(targets->size()) + " entries for " +
                           std::to_string(selected.size()) + " faces; give 4 per face (three angles, area)");
    }
    auto face_area = [&](int f) {
      return 0.5 * (rest.row(faces(f, 1)) - rest.row(faces(f, 0))).cross(rest.row(faces(f, 2)) - rest.row(faces(f, 0))).norm();
    };
    double total_area = 0;
    for (int f = 0; f < faces.rows(); ++f) total_area += face_area(f);
    if (!(total_area > 0)) throw Error(kId, "the reference mesh has no area");
    struct Pending {
      int face;
      bool angles, area;
      Eigen::Vector3d target_angles;
      double target_area, scale;
    };
    std::vector<Pending> pending;
    for (size_t i = 0; i < selected.size(); ++i) {
      const int f = selected[i];
      const std::string where = "face " + std::to_string(f);
      if (f < 0 || f >= faces.rows()) throw Error(kId, where + " outside [0, " + std::to_string(faces.rows()) + ")");
      const Eigen::Vector4d t = targets->segment<4>(4 * i);
      const int angle_nans = std::isnan(t[0]) + std::isnan(t[1]) + std::isnan(t[2]);
      if (angle_nans != 0 && angle_nans != 3) {
        throw Error(kId, where + ": give all three target angles or none (NaN)");
      }
      Pending p{f, angle_nans == 0, !std::isnan(t[3]), t.head<3>(), t[3], 0};
      if (p.angles) {
        // A triangle's angles sum to pi: other targets have no minimizer to converge to.
        if (!t.head<3>().allFinite() || t.head<3>().minCoeff() <= 0 || std::abs(t.head<3>().sum() - M_PI) > 1e-6) {
          throw Error(kId, where + ": target angles must be positive and sum to pi (radians), got sum " +
                               std::to_string(t.head<3>().sum()));
        }
      }
      if (p.area && !(t[3] > 0 && std::isfinite(t[3]))) {
        throw Error(kId, where + ": the target area must be positive and finite, got " + std::to_string(t[3]));
      }
      const double area = face_area(f);
      if (!(area > 0)) throw Error(kId, where + " has zero area on the reference mesh");
      const std::vector<int> corners = {faces(f, 0), faces(f, 1), faces(f, 2)};
      const double vertex_weight = constraint::MeanVertexWeight(context, corners, {1.0, 1.0, 1.0});
      p.scale = weight_ * vertex_weight * area / total_area;
      if (p.angles || p.area) pending.push_back(p);
    }
    if (weight_ == 0) return 0;
    int added = 0;
    for (const Pending& p : pending) {
      const bool angles = p.angles && angle_weight_ > 0, area = p.area && area_weight_ > 0;
      if (!angles && !area) continue;
      std::vector<double*> blocks = {context.positions + 3 * faces(p.face, 0), context.positions + 3 * faces(p.face, 1),
                                     context.positions + 3 * faces(p.face, 2)};
      problem->AddResidualBlock(new TriangleMetricCost(angles, p.target_angles, std::sqrt(p.scale * angle_weight_),
                                                       area, p.target_area, std::sqrt(p.scale * area_weight_)),
                                nullptr, blocks);
      ++added;
    }
    return added;
  }

 private:
  double weight_;
  double angle_weight_;
  double area_weight_;
};

ParameterSpec DoubleParameter(const char* name, double value, const char* tooltip) {
  ParameterSpec spec;
  spec.name = name;
  spec.type = ParameterType::kDouble;
  spec.default_value = value;
  spec.minimum = 0.0;
  spec.unit = "";
  spec.tooltip = tooltip;
  return spec;
}

void Register(PluginRegistrar& registrar) {
  EnergyBlockDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Per-triangle metric targets";
  descriptor.description =
      "Per-triangle angle and area targets (thesis Sec. 3.3.2, Figs. 3.5 and 3.18): k / A_M "
      "sum_f A_f [k_angle sum_u (alpha_u' - alphahat_u)^2 (eq. 3.11) + k_area (sqrt(A'/Ahat) - "
      "sqrt(Ahat/A'))^2 (eq. 3.8 minus its minimum 2)], weighted as in eq. 3.10. "
      "targets_per_element: 4 values per selected face (three angles in radians in face vertex "
      "order, then the area; NaN = no target). Scale invariant.";
  descriptor.parameters.push_back(DoubleParameter("weight", 1.0, "Weight k of the per-triangle targets."));
  descriptor.parameters.push_back(
      DoubleParameter("angle_weight", 1.0, "Relative weight k_angle of the angle targets (3.11)."));
  descriptor.parameters.push_back(
      DoubleParameter("area_weight", 1.0, "Relative weight k_area of the area targets (3.8)."));
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<EnergyBlock> {
    return std::make_unique<TriangleMetricEnergy>(GetDouble(values, "weight"), GetDouble(values, "angle_weight"),
                                                  GetDouble(values, "area_weight"));
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("energy_triangle_metric", formwork::Register)
