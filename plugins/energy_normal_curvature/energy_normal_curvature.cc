// SPDX-License-Identifier: MIT
// Plugin "energy_normal_curvature": the normal curvature constraint of thesis eqs. (3.17) and
// (3.18),
//   kappa_i = 2 sin(beta_i / 2) / l_qi,                             (3.17)
//   E_nc    = k sqrt(A_M) sum_i l_qi (kappa_i' - kappahat_i)^2,      (3.18)
// over the segments i of a surface path (Fig. 3.4 right, Fig. 3.7). Exactly what is computed,
// for segment i from path point a to path point b (deformed positions):
//   * vertex normals N_v: the normalized area-weighted normal, N_v = normalize(sum over the
//     faces f around v of (x1 - x0) x (x2 - x0)) = normalize(sum_f 2 A_f n_f). The thesis does
//     not name a vertex normal; this one is built from the face-area gradients of (A.1) only,
//     so its derivative is exact and cheap (no angle derivatives, A.3, needed);
//   * the surface normal at a path point: barycentric interpolation of the vertex normals of
//     its face, normalized: n = normalize(sum_k w_k N_vk) (Sec. 3.3.2, "continuous surface
//     normal vectors are defined using barycentric interpolation of vertex normals");
//   * the segment: t = p_b - p_a, l_qi = |t|, centre q_i = (p_a + p_b) / 2;
//   * the osculating plane at q_i is spanned by the normal there, taken as the interpolation
//     n_a + n_b at the midpoint, and the tangent t; its unit normal is c = normalize((n_a + n_b) x t);
//   * beta_i is the signed angle from the projection of n_a to the projection of n_b onto that
//     plane: beta = atan2((n_a x n_b) . c, n_a . n_b - (n_a . c)(n_b . c)) (the components
//     along c drop out of the cross term, so this is the angle between n*_a and n*_b);
//   * the sign: positive when the normal turns towards the direction of travel, as on a sphere
//     with outward normals (convex, like the sign of beta(e) in 3.13); a sphere of radius r
//     gives kappa = 1/r along any great circle with exact normals (then l = 2 r sin(beta/2)).
// Using the signed angle (not |n*_b - n*_a|) keeps kappa smooth through zero, so a target of 0
// (a straight section, the cylinder's axis) has a well-defined Gauss-Newton step.
//
// Residual per segment: r_i = sqrt(k sqrt(A_M) l_qi w_i) (kappa_i' - kappahat_i), with A_M the
// reference mesh's area, l_qi the reference segment length (unprimed in 3.18) and w_i the
// barycentric-weighted mean of the per-vertex weights of the segment's points (1 without).
// Units: sqrt(A_M) l_qi kappa^2 is dimensionless, so the energy is scale invariant (3.3.3).
// A residual depends on the one-rings of the (up to six) vertices of its two points. Each
// residual computes the vertex normals it needs itself: a path point's normals are shared by at
// most its two segments, so this costs at most twice the work of a per-evaluation cache
// (STYLE's EvaluationCallback) and keeps every cost function self-contained for Ceres' threads.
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

constexpr const char* kId = "energy.normal_curvature";

using constraint::LocalVertices;
using constraint::NormalizeJacobian;
using constraint::PointStencil;
using constraint::Skew;
using Jacobian3 = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using JacobianRow = Eigen::Matrix<double, 1, Eigen::Dynamic>;

// A vertex whose normal the residual needs: its faces as local vertex indices, in the mesh's
// orientation (so the cross products point outwards on the fixtures).
struct NormalStencil {
  int local = -1;
  std::vector<std::array<int, 3>> faces;
};

struct SegmentStencil {
  PointStencil a, b;
  std::vector<NormalStencil> normals;  // one per distinct vertex of a and b
  // For each point vertex k of a (resp. b), the index into `normals`.
  std::array<int, 3> normal_of_a{}, normal_of_b{};
};

class NormalCurvatureCost final : public constraint::VertexCostFunction {
 public:
  NormalCurvatureCost(int num_vertices, SegmentStencil stencil, double scale, double target)
      : VertexCostFunction(num_vertices, 1), stencil_(std::move(stencil)), scale_(scale), target_(target) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int columns = 3 * static_cast<int>(parameter_block_sizes().size());
    const bool want = jacobians != nullptr;
    auto x = [&](int local) { return Eigen::Vector3d(parameters[local]); };

    // Unit area-weighted vertex normals and their 3 x columns Jacobians.
    std::vector<Eigen::Vector3d> normal(stencil_.normals.size());
    std::vector<Jacobian3> normal_jacobian(stencil_.normals.size());
    for (size_t q = 0; q < stencil_.normals.size(); ++q) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      Jacobian3 d_sum;
      if (want) d_sum = Jacobian3::Zero(3, columns);
      for (const std::array<int, 3>& f : stencil_.normals[q].faces) {
        const Eigen::Vector3d x0 = x(f[0]), x1 = x(f[1]), x2 = x(f[2]);
        sum += (x1 - x0).cross(x2 - x0);
        if (!want) continue;
        // d[(x1 - x0) x (x2 - x0)] = [x2 - x1]x dx0 + [x0 - x2]x dx1 + [x1 - x0]x dx2.
        d_sum.middleCols<3>(3 * f[0]) += Skew(x2 - x1);
        d_sum.middleCols<3>(3 * f[1]) += Skew(x0 - x2);
        d_sum.middleCols<3>(3 * f[2]) += Skew(x1 - x0);
      }
      // No normal (every face around the vertex collapsed): reject the step.
      if (!(sum.norm() > 0) || !sum.allFinite()) return false;
      normal[q] = sum.normalized();
      if (want) normal_jacobian[q] = NormalizeJacobian(sum) * d_sum;
    }

    // Interpolated unit normal and position of a path point.
    auto point = [&](const PointStencil& p, const std::array<int, 3>& normal_of, Eigen::Vector3d* position,
                     Eigen::Vector3d* unit, Jacobian3* d_position, Jacobian3* d_unit) -> bool {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      *position = Eigen::Vector3d::Zero();
      Jacobian3 d_m;
      if (want) {
        d_m = Jacobian3::Zero(3, columns);
        *d_position = Jacobian3::Zero(3, columns);
      }
      for (int k = 0; k < p.count; ++k) {
        m += p.weight[k] * normal[normal_of[k]];
        *position += p.weight[k] * x(p.local[k]);
        if (!want) continue;
        d_m += p.weight[k] * normal_jacobian[normal_of[k]];
        d_position->middleCols<3>(3 * p.local[k]) += p.weight[k] * Eigen::Matrix3d::Identity();
      }
      if (!(m.norm() > 0)) return false;  // opposite vertex normals cancel
      *unit = m.normalized();
      if (want) *d_unit = NormalizeJacobian(m) * d_m;
      return true;
    };
    Eigen::Vector3d pa, pb, na, nb;
    Jacobian3 d_pa, d_pb, d_na, d_nb;
    if (!point(stencil_.a, stencil_.normal_of_a, &pa, &na, &d_pa, &d_na)) return false;
    if (!point(stencil_.b, stencil_.normal_of_b, &pb, &nb, &d_pb, &d_nb)) return false;

    const Eigen::Vector3d t = pb - pa;
    const double l = t.norm();
    if (!(l > 0) || !std::isfinite(l)) return false;  // collapsed segment: no tangent
    const Eigen::Vector3d s = na + nb;
    const Eigen::Vector3d c_raw = s.cross(t);
    // The normal along the tangent (or the end normals opposite): no osculating plane.
    if (!(c_raw.norm() > 1e-300)) return false;
    const Eigen::Vector3d c = c_raw.normalized();
    const double y = na.cross(nb).dot(c);
    const double xx = na.dot(nb) - na.dot(c) * nb.dot(c);
    if (!(xx * xx + y * y > 0)) return false;
    const double beta = std::atan2(y, xx);
    const double kappa = 2 * std::sin(beta / 2) / l;
    residuals[0] = scale_ * (kappa - target_);
    if (!want) return true;

    const Jacobian3 d_t = d_pb - d_pa;
    const JacobianRow d_l = (t / l).transpose() * d_t;
    const Jacobian3 d_s = d_na + d_nb;
    // d(s x t) = -[t]x ds + [s]x dt.
    const Jacobian3 d_c = NormalizeJacobian(c_raw) * (-Skew(t) * d_s + Skew(s) * d_t);
    const JacobianRow d_y = nb.cross(c).transpose() * d_na + c.cross(na).transpose() * d_nb +
                            na.cross(nb).transpose() * d_c;
    const JacobianRow d_x = nb.transpose() * d_na + na.transpose() * d_nb -
                            nb.dot(c) * (c.transpose() * d_na + na.transpose() * d_c) -
                            na.dot(c) * (c.transpose() * d_nb + nb.transpose() * d_c);
    const JacobianRow d_beta = (xx * d_y - y * d_x) / (xx * xx + y * y);
    const JacobianRow d_kappa = std::cos(beta / 2) / l * d_beta - kappa / l * d_l;
    Scatter(scale_ * d_kappa, jacobians);
    return true;
  }

 private:
  SegmentStencil stencil_;
  double scale_;
  double target_;
};

// Faces around each vertex, from the face list (boundary vertices have an open fan).
std::vector<std::vector<int>> VertexFaces(const FaceIndices& faces, int num_vertices) {
  std::vector<std::vector<int>> around(num_vertices);
  for (int f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) around[faces(f, k)].push_back(f);
  }
  return around;
}

class NormalCurvatureEnergy final : public EnergyBlock {
 public:
  explicit NormalCurvatureEnergy(double weight) : weight_(weight) {}

  int AddResiduals(const EnergyContext& context, ceres::Problem* problem) const override {
    constraint::CheckContext(kId, context, problem);
    std::vector<Term> terms = Prepare(context);
    const int num_segments = context.selection.path->num_segments();
    const Eigen::VectorXd* per_segment = context.selection.targets_per_element;
    if (per_segment && per_segment->size() != num_segments) {
      throw Error(kId, "targets_per_element has " + std::to_string(per_segment->size()) +
                           " entries; give one curvature per path segment (" +
                           std::to_string(num_segments) + ")");
    }
    if (per_segment ? !per_segment->allFinite() : !std::isfinite(context.selection.target)) {
      throw Error(kId, "the target curvature is not finite");
    }
    if (weight_ == 0) return 0;
    const double root_area = std::sqrt(constraint::ReferenceArea(kId, *context.reference));
    for (Term& term : terms) {
      const double target = per_segment ? (*per_segment)[term.segment] : context.selection.target;
      const double scale = std::sqrt(weight_ * root_area * term.rest_length * term.vertex_weight);
      problem->AddResidualBlock(new NormalCurvatureCost(term.local.size(), std::move(term.stencil), scale, target),
                                nullptr, term.local.Blocks(context.positions));
    }
    return static_cast<int>(terms.size());
  }

  /// The mean normal curvature along the path at context.positions, each segment weighted by
  /// its reference length as in (3.18): sum_i l_qi kappa_i / sum_i l_qi. A factor of it gives
  /// one target for the whole path (like the horse's spine set to its average, Fig. 3.12).
  /// NaN where the deformed geometry has no curvature (a collapsed segment or normal).
  std::optional<double> Measure(const EnergyContext& context) const override {
    constraint::CheckGeometry(kId, context);
    double weighted = 0, total = 0;
    for (Term& term : Prepare(context)) {
      const NormalCurvatureCost cost(term.local.size(), std::move(term.stencil), 1.0, 0.0);
      weighted += term.rest_length * constraint::EvaluateResiduals(cost, term.local.Blocks(context.positions))[0];
      total += term.rest_length;
    }
    return weighted / total;
  }

 private:
  // One segment's residual before its weight and target are known.
  struct Term {
    int segment = 0;
    LocalVertices local;
    SegmentStencil stencil;
    double rest_length = 0;
    double vertex_weight = 1;
  };

  // Checks the path and builds every segment's stencil: its two points and the one-rings of
  // their vertices (for the vertex normals), over deduplicated vertex blocks.
  static std::vector<Term> Prepare(const EnergyContext& context) {
    const SurfacePath* path = context.selection.path;
    if (!path) throw Error(kId, "no path in the selection");
    const int num_segments = path->num_segments();
    if (num_segments < 1) {
      throw Error(kId, "the path has " + std::to_string(path->points.size()) +
                           " points; a normal curvature needs at least 2");
    }
    const Mesh& reference = *context.reference;
    const FaceIndices faces = reference.faces();
    const Positions rest = reference.positions();
    const std::vector<std::vector<int>> around = VertexFaces(faces, reference.num_vertices());
    std::vector<PointStencil> points;
    for (size_t i = 0; i < path->points.size(); ++i) {
      points.push_back(constraint::MakeStencil(kId, faces, path->points[i], static_cast<int>(i), nullptr));
    }
    std::vector<Term> terms;
    for (int i = 0; i < num_segments; ++i) {
      const PointStencil& a0 = points[i];
      const PointStencil& b0 = points[(i + 1) % points.size()];
      // A repeated point has no segment to measure along (e.g. where two shortest paths join).
      if (constraint::SameSurfacePoint(a0, b0)) continue;
      Term term;
      term.segment = i;
      term.rest_length = (b0.Position(rest) - a0.Position(rest)).norm();
      if (!(term.rest_length > 0)) {
        throw Error(kId, "segment " + std::to_string(i) + " has zero length on the reference mesh");
      }
      SegmentStencil& stencil = term.stencil;
      stencil.a = a0;
      stencil.b = b0;
      std::vector<int> point_vertices;
      std::vector<double> shares;
      auto add_point = [&](PointStencil& p, std::array<int, 3>& normal_of) {
        for (int k = 0; k < p.count; ++k) {
          p.local[k] = term.local.Add(p.vertex[k]);
          point_vertices.push_back(p.vertex[k]);
          shares.push_back(p.weight[k]);
          int found = -1;
          for (size_t q = 0; q < stencil.normals.size(); ++q) {
            if (stencil.normals[q].local == p.local[k]) found = static_cast<int>(q);
          }
          if (found < 0) {
            if (around[p.vertex[k]].empty()) {
              throw Error(kId, "path vertex " + std::to_string(p.vertex[k]) + " is in no face");
            }
            NormalStencil normal;
            normal.local = p.local[k];
            for (int f : around[p.vertex[k]]) {
              normal.faces.push_back({term.local.Add(faces(f, 0)), term.local.Add(faces(f, 1)), term.local.Add(faces(f, 2))});
            }
            stencil.normals.push_back(std::move(normal));
            found = static_cast<int>(stencil.normals.size()) - 1;
          }
          normal_of[k] = found;
        }
      };
      add_point(stencil.a, stencil.normal_of_a);
      add_point(stencil.b, stencil.normal_of_b);
      term.vertex_weight = constraint::MeanVertexWeight(context, point_vertices, shares);
      terms.push_back(std::move(term));
    }
    if (terms.empty()) throw Error(kId, "the path has no segment of non-zero length");
    return terms;
  }

  double weight_;
};

void Register(PluginRegistrar& registrar) {
  EnergyBlockDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Normal curvature along a path";
  descriptor.description =
      "Normal curvature of the surface along a path (thesis eqs. 3.17, 3.18): per segment, "
      "kappa = 2 sin(beta/2) / l with beta the signed angle between the barycentrically "
      "interpolated, normalized area-weighted vertex normals at the segment's ends projected "
      "onto the osculating plane; E = k sqrt(A_M) sum_i l_i (kappa_i' - kappahat_i)^2. Target "
      "kappahat (1/length, positive where convex with outward normals) from selection.target "
      "or one per segment in targets_per_element; scale invariant.";
  ParameterSpec weight;
  weight.name = "weight";
  weight.type = ParameterType::kDouble;
  weight.default_value = 1.0;
  weight.minimum = 0.0;
  weight.unit = "";
  weight.tooltip = "Weight k of the normal curvature constraint.";
  descriptor.parameters.push_back(weight);
  descriptor.create = [](const ParameterValues& values) -> std::unique_ptr<EnergyBlock> {
    return std::make_unique<NormalCurvatureEnergy>(GetDouble(values, "weight"));
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("energy_normal_curvature", formwork::Register)
