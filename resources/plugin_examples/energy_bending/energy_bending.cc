// SPDX-License-Identifier: MIT
// Out-of-tree example plugin "energy_bending": the energy block energy.bending, discrete
// bending by dihedral-angle preservation per interior edge,
//   E = k sum_e w_e (theta'_e - theta_e)^2,   w_e = 3 |e|^2 / (A_1 + A_2),
// with theta_e the signed dihedral angle of edge e on the reference mesh, theta'_e on the
// deformed mesh, |e| the reference edge length and A_1, A_2 the reference areas of its two
// faces (the weighting of Discrete Shells, Grinspun et al. 2003). w_e is dimensionless, so like
// the thesis's energies (Sec. 3.3.3) E does not change when the mesh and its deformation are
// scaled together. It complements energy.curvature: the same kind of shape preservation,
// cheaper (one scalar residual over four vertices per edge) but not invariant under a change
// of the triangulation. Per-vertex weights, if given, scale each edge by the mean of its two
// vertices' weights.
//
// Built outside the source tree against the installed package:
//   find_package(Formwork CONFIG REQUIRED)
//   formwork_add_plugin(energy_bending SOURCES energy_bending.cc)
// and loaded by pointing FORMWORK_PLUGIN_PATH at the folder the module is written to.
#include <ceres/problem.h>
#include <ceres/sized_cost_function.h>

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "formwork/energy_block.h"
#include "formwork/energy_support.h"
#include "formwork/error.h"
#include "formwork/plugin_api.h"

namespace {

constexpr const char* kId = "energy.bending";

using Vector3 = Eigen::Vector3d;

// The signed dihedral angle at edge (a, b) between face 1 = (a, b, c) and face 2 = (b, a, d):
// 0 where the two faces are coplanar, positive where the surface turns away from face 1's
// normal (convex for outward normals), in (-pi, pi].
double DihedralAngle(const Vector3& a, const Vector3& b, const Vector3& c, const Vector3& d) {
  const Vector3 e = b - a;
  const Vector3 n1 = e.cross(c - a);
  const Vector3 n2 = (a - b).cross(d - b);
  return std::atan2(n1.cross(n2).dot(e.normalized()), n1.dot(n2));
}

// r = s (theta'(a, b, c, d) - theta), s = sqrt(k w_e). Gradients of the dihedral angle (A.2
// style, from the wing heights): a wing vertex moving along its face's normal by t turns the
// face by t / h, h = |N| / |e|, so d theta / d c = |e| N1 / |N1|^2 and likewise for d with N2;
// the edge vertices follow from invariance under translations and rotations (Bridson et al.
// 2003): d theta / d a = ((c - b).e^) N1/|N1|^2 + ((d - b).e^) N2/|N2|^2, d theta / d b =
// -((c - a).e^) N1/|N1|^2 - ((d - a).e^) N2/|N2|^2, all times the sign of the angle convention.
class DihedralCost final : public ceres::SizedCostFunction<1, 3, 3, 3, 3> {
 public:
  DihedralCost(double scale, double rest_angle) : scale_(scale), rest_angle_(rest_angle) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Vector3> a(parameters[0]), b(parameters[1]), c(parameters[2]), d(parameters[3]);
    const Vector3 e = b - a;
    const double length = e.norm();
    const Vector3 n1 = e.cross(c - a);
    const Vector3 n2 = (a - b).cross(d - b);
    const double q1 = n1.squaredNorm(), q2 = n2.squaredNorm();
    // A degenerate face has no normal: reject the point rather than report a gradient.
    if (!(length > 0) || !(q1 > 0) || !(q2 > 0)) return false;
    const Vector3 unit = e / length;
    double angle = std::atan2(n1.cross(n2).dot(unit), n1.dot(n2));
    // The difference to the rest angle taken in (-pi, pi], so a fold through +-pi is a small
    // change, not a jump of 2 pi.
    double difference = angle - rest_angle_;
    if (difference > M_PI) difference -= 2 * M_PI;
    if (difference <= -M_PI) difference += 2 * M_PI;
    residuals[0] = scale_ * difference;
    if (!jacobians) return true;
    const Vector3 g1 = n1 / q1, g2 = n2 / q2;
    const Vector3 dc = -length * g1;
    const Vector3 dd = -length * g2;
    const Vector3 da = -((c - b).dot(unit) * g1 + (d - b).dot(unit) * g2);
    const Vector3 db = (c - a).dot(unit) * g1 + (d - a).dot(unit) * g2;
    const Vector3* gradients[] = {&da, &db, &dc, &dd};
    for (int k = 0; k < 4; ++k) {
      if (jacobians[k]) Eigen::Map<Vector3>{jacobians[k]} = scale_ * *gradients[k];
    }
    return true;
  }

 private:
  double scale_;
  double rest_angle_;
};

// One interior edge: its vertices a, b and the wings c (face 1 = a, b, c) and d (face 2).
struct Hinge {
  int a, b, c, d;
  int face1, face2;
};

// Every interior edge once, from the half-edges (a, b) with a < b and their twins (b, a).
// Throws formwork::Error for an edge with more than two faces (the engine's meshes are
// manifold, so this only guards the contract).
std::vector<Hinge> InteriorEdges(const formwork::FaceIndices& faces) {
  std::map<std::pair<int, int>, std::pair<int, int>> half_edges;  // (from, to) -> (face, opposite)
  for (int f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::pair<int, int> key(faces(f, k), faces(f, (k + 1) % 3));
      if (!half_edges.emplace(key, std::make_pair(f, faces(f, (k + 2) % 3))).second) {
        throw formwork::Error(kId, "edge (" + std::to_string(key.first) + ", " + std::to_string(key.second) +
                                       ") appears twice with the same orientation: not a manifold mesh");
      }
    }
  }
  std::vector<Hinge> hinges;
  for (const auto& [key, value] : half_edges) {
    if (key.first > key.second) continue;
    const auto twin = half_edges.find({key.second, key.first});
    if (twin == half_edges.end()) continue;  // a boundary edge
    hinges.push_back({key.first, key.second, value.second, twin->second.second, value.first, twin->second.first});
  }
  return hinges;
}

class BendingEnergy final : public formwork::EnergyBlock {
 public:
  explicit BendingEnergy(double weight) : weight_(weight) {}

  int AddResiduals(const formwork::EnergyContext& context, ceres::Problem* problem) const override {
    if (!context.reference || !context.positions) throw formwork::Error(kId, "needs a reference mesh and positions");
    const formwork::Mesh& mesh = *context.reference;
    formwork::CheckVertexWeights(kId, context, mesh.num_vertices());
    if (weight_ == 0) return 0;
    const formwork::Positions p = mesh.positions();
    const formwork::FaceIndices faces = mesh.faces();
    const std::vector<Hinge> hinges = InteriorEdges(faces);
    int added = 0;
    for (const Hinge& h : hinges) {
      const Vector3 a = p.row(h.a), b = p.row(h.b), c = p.row(h.c), d = p.row(h.d);
      const double area = 0.5 * ((b - a).cross(c - a).norm() + (a - b).cross(d - b).norm());
      if (!(area > 0)) throw formwork::Error(kId, "a face next to edge (" + std::to_string(h.a) + ", " +
                                                      std::to_string(h.b) + ") has zero area on the reference mesh");
      double w = 3 * (b - a).squaredNorm() / area;
      if (context.vertex_weights) w *= 0.5 * ((*context.vertex_weights)[h.a] + (*context.vertex_weights)[h.b]);
      if (w == 0) continue;
      double* x = context.positions;
      problem->AddResidualBlock(new DihedralCost(std::sqrt(weight_ * w), DihedralAngle(a, b, c, d)), nullptr,
                                x + 3 * h.a, x + 3 * h.b, x + 3 * h.c, x + 3 * h.d);
      ++added;
    }
    return added;
  }

 private:
  double weight_;
};

void Register(formwork::PluginRegistrar& registrar) {
  formwork::EnergyBlockDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Bending (dihedral angles)";
  descriptor.description =
      "Discrete bending energy (example plugin): k sum_e w_e (theta'_e - theta_e)^2 over the "
      "interior edges, theta the signed dihedral angle, w_e = 3 |e|^2 / (A_1 + A_2) from the "
      "reference mesh (Discrete Shells weighting, dimensionless: scale invariant like the "
      "thesis's energies, Sec. 3.3.3). One residual per interior edge over its four vertices; "
      "zero at the rest shape. Per-vertex weights scale each edge by the mean of its two "
      "vertices' weights.";
  formwork::ParameterSpec weight;
  weight.name = "weight";
  weight.type = formwork::ParameterType::kDouble;
  weight.default_value = 1.0;
  weight.minimum = 0.0;
  weight.tooltip = "Weight k of the bending energy; 0 leaves it out.";
  descriptor.parameters.push_back(weight);
  descriptor.create = [](const formwork::ParameterValues& values) -> std::unique_ptr<formwork::EnergyBlock> {
    return std::make_unique<BendingEnergy>(formwork::GetDouble(values, "weight"));
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace

FORMWORK_PLUGIN("energy_bending", Register)
