// SPDX-License-Identifier: MIT
// Plugin "energy_curvature": the principal-curvature preservation energy of thesis eq. (3.12),
//   E_pc = sum_i A_vi [(kappa'_1,i - kappa_1,i)^2 + (kappa'_2,i - kappa_2,i)^2],
// with the curvatures from the Cohen-Steiner-Morvan tensor (3.13) over the barycentric region
// or a larger union of barycentric regions, and the analytic derivatives of Appendix A.1.2.
// Targets may also be intervals (a clamp used as a bound, 3.6): then each difference is the
// distance of kappa'_j,i to its interval, zero inside.
#include <ceres/cost_function.h>
#include <ceres/problem.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "formwork/curvature_tensor.h"
#include "formwork/energy_block.h"
#include "formwork/energy_support.h"
#include "formwork/error.h"
#include "formwork/geometry.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace {

constexpr const char* kId = "energy.curvature";

// A vertex's target: a point (kappa-hat_1, kappa-hat_2), or with `interval` the intervals
// [target[j], upper[j]].
struct VertexTarget {
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
  Eigen::Vector2d upper = Eigen::Vector2d::Zero();
  bool interval = false;
};

// The residual of vertex i from its tensor value: r = scale (kappa'_1 - kappa_1, kappa'_2 -
// kappa_2) and, if `jacobian` is given, the 2 x 3 row-major block of each local vertex l at
// jacobian + 6 l (null entries of `blocks` are skipped). For an interval target r_j = scale
// (kappa'_j - clamp(kappa'_j, lower_j, upper_j)), the signed distance to the interval, whose
// derivative is kappa'_j's outside and zero inside (r_j^2 is continuously differentiable
// across the ends, which is what Gauss-Newton needs). False where r is not finite.
bool CurvatureResidual(const CurvatureTensorValue& value, const VertexTarget& target, double scale,
                       UmbilicDerivative umbilic, CylindricDerivative cylindric, int num_vertices,
                       double* residuals, double* const* blocks) {
  const PrincipalCurvatures pc = SelectPrincipalCurvatures(value.tensor, value.normal);
  // Row factors of the Jacobian: 1, or 0 where a curvature is inside its interval.
  double active[2] = {1.0, 1.0};
  if (!target.interval) {
    residuals[0] = scale * (pc.kappa1 - target.target[0]);
    residuals[1] = scale * (pc.kappa2 - target.target[1]);
  } else {
    const double kappa[2] = {pc.kappa1, pc.kappa2};
    for (int j = 0; j < 2; ++j) {
      double nearest = kappa[j];
      if (kappa[j] < target.target[j]) {
        nearest = target.target[j];
      } else if (kappa[j] > target.upper[j]) {
        nearest = target.upper[j];
      } else {
        active[j] = 0.0;
      }
      residuals[j] = scale * (kappa[j] - nearest);
    }
  }
  // Non-finite input (a solver probing a wild step) is reported as a failed evaluation, which
  // makes Ceres reject the step instead of propagating NaN.
  if (!std::isfinite(residuals[0]) || !std::isfinite(residuals[1])) return false;
  if (!blocks) return true;
  for (int l = 0; l < num_vertices; ++l) {
    if (!blocks[l]) continue;  // a constant (fixed) vertex block
    double* jacobian = blocks[l];  // 2 x 3 row-major
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector2d d = PrincipalCurvatureDerivative(pc, value.derivatives[3 * l + c], umbilic, cylindric);
      jacobian[c] = active[0] * scale * d[0];
      jacobian[3 + c] = active[1] * scale * d[1];
    }
  }
  return true;
}

// The curvature energy's shared quantities at one evaluation point (energy_support.h). Each
// dihedral angle enters the tensors of both endpoints of its edge (and of every larger region
// holding the edge) and each face area the |B| of its three vertices, so they are computed
// once per point in pass 0 (faces, then edges), with their derivatives when Jacobians are
// wanted; pass 1 assembles every vertex's tensor (3.13) from them exactly as
// EvaluateCurvatureTensor does (same terms, same order) and stores each residual block's
// residuals and Jacobian, which the cost functions then copy.
class SharedCurvature final : public SharedQuantities {
 public:
  struct FaceTerm {
    int face;         // into faces_
    int i, j, k;      // local vertices
    double fraction;  // B_f
  };
  struct EdgeTerm {
    int edge;  // into edges_
    int a, b, left, right;
    double fraction;  // B_e
  };
  struct Term {
    std::vector<int> vertices;  // global, the stencil's order
    std::vector<FaceTerm> faces;
    std::vector<EdgeTerm> edges;
    VertexTarget target;
    double scale = 1;
    UmbilicDerivative umbilic = UmbilicDerivative::kTangentAverage;
    CylindricDerivative cylindric = CylindricDerivative::kTrace;
    int jacobian_offset = 0;  // into jacobians_: 6 doubles per local vertex
  };

  // `num_faces`, `num_edges`: the mesh's, whose ids the stencils carry.
  SharedCurvature(const double* positions, int num_vertices, int num_faces, int num_edges)
      : positions_(positions), snapshot_(3 * static_cast<size_t>(num_vertices), 0.0),
        face_slot_(static_cast<size_t>(num_faces), -1), edge_slot_(static_cast<size_t>(num_edges), -1) {}

  // Adds the term of one stencil; returns its index (the cost function's handle).
  int Add(const CurvatureStencil& stencil, const VertexTarget& target, double scale,
          UmbilicDerivative umbilic, CylindricDerivative cylindric) {
    Term term;
    term.vertices = stencil.vertices;
    term.target = target;
    term.scale = scale;
    term.umbilic = umbilic;
    term.cylindric = cylindric;
    auto global = [&](int local) { return stencil.vertices[static_cast<size_t>(local)]; };
    // A mesh face (edge) has the same vertices, in the same order, in every stencil, so its
    // id finds the one shared slot.
    for (const CurvatureStencil::Face& f : stencil.faces) {
      int& slot = face_slot_.at(static_cast<size_t>(f.id));
      if (slot < 0) {
        slot = static_cast<int>(face_vertices_.size());
        face_vertices_.push_back({global(f.i), global(f.j), global(f.k)});
      }
      term.faces.push_back({slot, f.i, f.j, f.k, f.fraction});
    }
    for (const CurvatureStencil::Edge& e : stencil.edges) {
      int& slot = edge_slot_.at(static_cast<size_t>(e.id));
      if (slot < 0) {
        slot = static_cast<int>(edge_vertices_.size());
        edge_vertices_.push_back({global(e.a), global(e.b), global(e.left), global(e.right)});
      }
      term.edges.push_back({slot, e.a, e.b, e.left, e.right, e.fraction});
    }
    term.jacobian_offset = static_cast<int>(jacobian_size_);
    jacobian_size_ += 6 * term.vertices.size();
    terms_.push_back(std::move(term));
    return static_cast<int>(terms_.size()) - 1;
  }

  // Called once the problem is built: sizes the per-term storage, drops the lookup tables.
  void Finish() {
    residuals_.assign(2 * terms_.size(), 0.0);
    ok_.assign(terms_.size(), 0);
    jacobians_.assign(jacobian_size_, 0.0);
    face_hot_.resize(face_vertices_.size());
    face_cold_.resize(face_vertices_.size());
    edge_hot_.resize(edge_vertices_.size());
    edge_cold_.resize(edge_vertices_.size());
    face_slot_ = std::vector<int>();
    edge_slot_ = std::vector<int>();
  }

  int num_passes() const override { return 2; }
  int pass_size(int pass) const override {
    return pass == 0 ? static_cast<int>(face_vertices_.size() + edge_vertices_.size())
                     : static_cast<int>(terms_.size());
  }

  void Begin(bool jacobians) override {
    valid_ = false;
    std::copy(positions_, positions_ + snapshot_.size(), snapshot_.begin());
    jacobians_valid_ = jacobians;
  }

  void Compute(int pass, int begin, int end, bool jacobians) override {
    if (pass == 0) {
      const int num_faces = static_cast<int>(face_vertices_.size());
      for (int item = begin; item < end; ++item) {
        if (item < num_faces) {
          ComputeFace(static_cast<size_t>(item), jacobians);
        } else {
          ComputeEdge(static_cast<size_t>(item - num_faces), jacobians);
        }
      }
      return;
    }
    CurvatureTensorValue value;
    std::vector<double*> blocks;
    for (int t = begin; t < end; ++t) {
      const Term& term = terms_[static_cast<size_t>(t)];
      Assemble(term, jacobians, &value);
      const int n = static_cast<int>(term.vertices.size());
      blocks.resize(static_cast<size_t>(n));
      for (int l = 0; l < n; ++l) blocks[static_cast<size_t>(l)] = jacobians_.data() + term.jacobian_offset + 6 * l;
      ok_[static_cast<size_t>(t)] = CurvatureResidual(value, term.target, term.scale, term.umbilic, term.cylindric, n,
                                                      &residuals_[2 * static_cast<size_t>(t)],
                                                      jacobians ? blocks.data() : nullptr);
    }
    if (end == static_cast<int>(terms_.size())) valid_ = true;  // (read only after the join)
  }

  // Answers the cost function of term `t` if the shared values are those of `parameters`
  // (and hold derivatives when `jacobians` asks for them). Returns false with `*answered` =
  // false when the caller must compute the residual itself.
  bool Lookup(int t, double const* const* parameters, double* residuals, double** jacobians,
              bool* answered) const {
    *answered = false;
    if (!valid_ || (jacobians && !jacobians_valid_)) return false;
    const Term& term = terms_[static_cast<size_t>(t)];
    const int n = static_cast<int>(term.vertices.size());
    for (int l = 0; l < n; ++l) {
      const double* now = parameters[l];
      const double* then = &snapshot_[3 * static_cast<size_t>(term.vertices[static_cast<size_t>(l)])];
      if (now[0] != then[0] || now[1] != then[1] || now[2] != then[2]) return false;
    }
    *answered = true;
    if (!ok_[static_cast<size_t>(t)]) return false;
    residuals[0] = residuals_[2 * static_cast<size_t>(t)];
    residuals[1] = residuals_[2 * static_cast<size_t>(t) + 1];
    if (!jacobians) return true;
    for (int l = 0; l < n; ++l) {
      if (!jacobians[l]) continue;
      const double* stored = jacobians_.data() + term.jacobian_offset + 6 * l;
      std::copy(stored, stored + 6, jacobians[l]);
    }
    return true;
  }

 private:
  // Per face and per edge, what every tensor reads (hot) apart from the derivative data read
  // only with Jacobians (cold), so that a residual-only pass touches little memory. What is
  // cheaper to recompute than to load (e e^T / |e| and its derivative) is recomputed.
  struct FaceHot {
    Eigen::Vector3d cross = Eigen::Vector3d::Zero();  // (pj - pi) x (pk - pi)
    double twice_area = 0;
  };
  struct FaceCold {
    // 0.5 n x (opposite edge), the area gradient of each vertex (zero for a zero-area face).
    Eigen::Vector3d gradient[3];
  };
  struct EdgeHot {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();  // pb - pa
    double length = 0;
    double beta = 0;
    bool contributes = false;  // false: collapsed edge or an undefined face normal
  };
  struct EdgeCold {
    Eigen::Vector3d d_beta[4];  // gradients at a, b, left, right
  };

  Eigen::Vector3d Position(int global) const {
    return Eigen::Map<const Eigen::Vector3d>(positions_ + 3 * static_cast<size_t>(global));
  }

  // The face and edge terms of EvaluateCurvatureTensor (curvature_tensor.cc), written the
  // same way so that both give the same values.
  void ComputeFace(size_t index, bool jacobians) {
    const std::array<int, 3>& v = face_vertices_[index];
    FaceHot& f = face_hot_[index];
    const Eigen::Vector3d pi = Position(v[0]), pj = Position(v[1]), pk = Position(v[2]);
    f.cross = (pj - pi).cross(pk - pi);
    f.twice_area = f.cross.norm();
    if (!jacobians) return;
    FaceCold& cold = face_cold_[index];
    if (f.twice_area > 0) {
      const Eigen::Vector3d unit = f.cross / f.twice_area;
      cold.gradient[0] = 0.5 * unit.cross(pk - pj);
      cold.gradient[1] = 0.5 * unit.cross(pi - pk);
      cold.gradient[2] = 0.5 * unit.cross(pj - pi);
    } else {
      for (Eigen::Vector3d& g : cold.gradient) g.setZero();
    }
  }

  void ComputeEdge(size_t index, bool jacobians) {
    const std::array<int, 4>& v = edge_vertices_[index];
    EdgeHot& edge = edge_hot_[index];
    const Eigen::Vector3d pa = Position(v[0]), pb = Position(v[1]), pl = Position(v[2]),
                          pr = Position(v[3]);
    edge.contributes = false;
    const Eigen::Vector3d e = pb - pa;
    const double length = e.norm();
    if (!(length > 0)) return;
    const Eigen::Vector3d cross_left = e.cross(pl - pa);
    const Eigen::Vector3d cross_right = (pa - pb).cross(pr - pb);
    const double twice_left = cross_left.norm(), twice_right = cross_right.norm();
    if (!(twice_left > 0) || !(twice_right > 0)) return;
    edge.contributes = true;
    edge.e = e;
    edge.length = length;
    const Eigen::Vector3d n_left = cross_left / twice_left, n_right = cross_right / twice_right;
    const Eigen::Vector3d unit = e / length;
    edge.beta = std::atan2(n_left.cross(n_right).dot(unit), n_left.dot(n_right));
    if (!jacobians) return;
    const double h_left = twice_left / length, h_right = twice_right / length;
    const double t_left = (pl - pa).dot(e) / (length * length);
    const double t_right = (pr - pa).dot(e) / (length * length);
    const Eigen::Vector3d g_left = n_left / h_left, g_right = n_right / h_right;
    EdgeCold& cold = edge_cold_[index];
    cold.d_beta[0] = (1 - t_left) * g_left + (1 - t_right) * g_right;
    cold.d_beta[1] = t_left * g_left + t_right * g_right;
    cold.d_beta[2] = -g_left;
    cold.d_beta[3] = -g_right;
  }

  void Assemble(const Term& term, bool jacobians, CurvatureTensorValue* value) const {
    const int n = static_cast<int>(term.vertices.size());
    value->tensor.setZero();
    value->area = 0;
    value->normal.setZero();
    value->derivatives.clear();
    if (jacobians) {
      area_gradient_.assign(static_cast<size_t>(n), Eigen::Vector3d::Zero());
      raw_.assign(3 * static_cast<size_t>(n), Eigen::Matrix3d::Zero());
    }
    for (const FaceTerm& f : term.faces) {
      const FaceHot& face = face_hot_[static_cast<size_t>(f.face)];
      value->area += f.fraction * 0.5 * face.twice_area;
      value->normal += f.fraction * 0.5 * face.cross;
      if (jacobians && face.twice_area > 0) {
        const FaceCold& cold = face_cold_[static_cast<size_t>(f.face)];
        area_gradient_[static_cast<size_t>(f.i)] += f.fraction * cold.gradient[0];
        area_gradient_[static_cast<size_t>(f.j)] += f.fraction * cold.gradient[1];
        area_gradient_[static_cast<size_t>(f.k)] += f.fraction * cold.gradient[2];
      }
    }
    Eigen::Matrix3d raw_tensor = Eigen::Matrix3d::Zero();
    for (const EdgeTerm& t : term.edges) {
      const EdgeHot& edge = edge_hot_[static_cast<size_t>(t.edge)];
      if (!edge.contributes) continue;
      const Eigen::Vector3d& e = edge.e;
      const double length = edge.length;
      const Eigen::Matrix3d outer = e * e.transpose() / length;  // |e| ebar ebar^T
      raw_tensor += edge.beta * t.fraction * outer;
      if (!jacobians) continue;
      const EdgeCold& cold = edge_cold_[static_cast<size_t>(t.edge)];
      const Eigen::Matrix3d beta_term = t.fraction * outer;
      const int local[4] = {t.a, t.b, t.left, t.right};
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 3; ++c) raw_[3 * static_cast<size_t>(local[r]) + c] += cold.d_beta[r][c] * beta_term;
      }
      const double s = edge.beta * t.fraction;
      for (int c = 0; c < 3; ++c) {
        Eigen::Matrix3d d = -e[c] / (length * length * length) * (e * e.transpose());
        d.row(c) += e.transpose() / length;
        d.col(c) += e / length;
        raw_[3 * static_cast<size_t>(t.b) + c] += s * d;
        raw_[3 * static_cast<size_t>(t.a) + c] -= s * d;
      }
    }
    if (!(value->area > 0)) {
      if (jacobians) value->derivatives.assign(3 * static_cast<size_t>(n), Eigen::Matrix3d::Zero());
      return;
    }
    const double inverse_area = 1.0 / value->area;
    value->tensor = raw_tensor * inverse_area;
    if (!jacobians) return;
    value->derivatives.resize(3 * static_cast<size_t>(n));
    for (int l = 0; l < n; ++l) {
      for (int c = 0; c < 3; ++c) {
        value->derivatives[3 * static_cast<size_t>(l) + c] =
            raw_[3 * static_cast<size_t>(l) + c] * inverse_area -
            value->tensor * (area_gradient_[static_cast<size_t>(l)][c] * inverse_area);
      }
    }
  }

  const double* positions_;
  std::vector<double> snapshot_;
  std::vector<std::array<int, 3>> face_vertices_;
  std::vector<std::array<int, 4>> edge_vertices_;
  std::vector<FaceHot> face_hot_;
  std::vector<FaceCold> face_cold_;
  std::vector<EdgeHot> edge_hot_;
  std::vector<EdgeCold> edge_cold_;
  std::vector<Term> terms_;
  std::vector<int> face_slot_, edge_slot_;  // mesh face / edge id -> slot, -1 if none yet
  size_t jacobian_size_ = 0;
  std::vector<double> residuals_;
  std::vector<char> ok_;
  std::vector<double> jacobians_;
  bool valid_ = false;
  bool jacobians_valid_ = false;
  // Per-thread scratch of Assemble.
  static thread_local std::vector<Eigen::Vector3d> area_gradient_;
  static thread_local std::vector<Eigen::Matrix3d> raw_;
};

thread_local std::vector<Eigen::Vector3d> SharedCurvature::area_gradient_;
thread_local std::vector<Eigen::Matrix3d> SharedCurvature::raw_;

// Residual of vertex i: r = sqrt(k w_i A_vi) (kappa'_1 - kappa_1, kappa'_2 - kappa_2), so |r|^2 is
// vertex i's term of k E_pc. Parameter blocks: the stencil's vertices (unique, 3 doubles each),
// the closed one-ring at the barycentric scale.
//
// With the problem's EvaluationCache (EnergyContext::cache) the face areas, dihedral angles and
// tensors are computed once per evaluation point, in parallel, by SharedCurvature, and
// Evaluate copies its residual block's values from there. Without a cache, or whenever the
// parameters are not the point the cache last prepared (Ceres' GradientChecker perturbs them
// without telling any callback), Evaluate computes the tensor of its own stencil from the
// parameters, as it always did; both give the same values to rounding.
class CurvatureCost final : public ceres::CostFunction {
 public:
  CurvatureCost(CurvatureStencil stencil, const VertexTarget& target, double scale,
                UmbilicDerivative umbilic, CylindricDerivative cylindric,
                std::shared_ptr<const SharedCurvature> shared, int term)
      : stencil_(std::move(stencil)), target_(target), scale_(scale), umbilic_(umbilic),
        cylindric_(cylindric), shared_(std::move(shared)), term_(term) {
    set_num_residuals(2);
    for (size_t i = 0; i < stencil_.vertices.size(); ++i) {
      mutable_parameter_block_sizes()->push_back(3);
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (shared_) {
      bool answered = false;
      const bool ok = shared_->Lookup(term_, parameters, residuals, jacobians, &answered);
      if (answered) {
        shared_->CountHit();
        return ok;
      }
      shared_->CountMiss();
    }
    CurvatureTensorValue value;
    EvaluateCurvatureTensor(stencil_, parameters, jacobians != nullptr, &value);
    return CurvatureResidual(value, target_, scale_, umbilic_, cylindric_,
                             static_cast<int>(stencil_.vertices.size()), residuals, jacobians);
  }

 private:
  CurvatureStencil stencil_;
  VertexTarget target_;
  double scale_;
  UmbilicDerivative umbilic_;
  CylindricDerivative cylindric_;
  std::shared_ptr<const SharedCurvature> shared_;  // null without a cache
  int term_ = -1;
};

class CurvatureEnergy final : public EnergyBlock {
 public:
  CurvatureEnergy(double weight, double scale, UmbilicDerivative umbilic, CylindricDerivative cylindric)
      : weight_(weight), scale_(scale), umbilic_(umbilic), cylindric_(cylindric) {}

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
    const Eigen::VectorXd* upper = context.selection.upper_targets_per_element;
    if (upper) {
      if (!given) throw Error(kId, "upper curvature targets without lower ones (targets_per_element)");
      if (upper->size() != given->size()) {
        throw Error(kId, "upper curvature targets have " + std::to_string(upper->size()) + " values for " +
                             std::to_string(given->size()) + " lower ones");
      }
      for (Eigen::Index k = 0; k < upper->size(); ++k) {
        // (also refuses NaN)
        if (!((*upper)[k] >= (*given)[k])) {
          throw Error(kId, "vertex " + std::to_string(k / 2) + ": upper target of kappa" + std::to_string(k % 2 + 1) +
                               " (" + std::to_string((*upper)[k]) + ") is below the lower one (" +
                               std::to_string((*given)[k]) + ")");
        }
      }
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
    std::shared_ptr<SharedCurvature> shared;
    if (context.cache) {
      shared = std::make_shared<SharedCurvature>(context.positions, n, reference.num_faces(),
                                                 static_cast<int>(reference.om().n_edges()));
    }
    std::vector<int> terms;  // the vertices that get a term
    std::vector<double> term_weights;
    for (int v = 0; v < n; ++v) {
      const double vertex_weight = context.vertex_weights ? (*context.vertex_weights)[v] : 1.0;
      const double w = weight_ * vertex_weight * areas[v];
      // Isolated vertices (A_v = 0) and zero-weight vertices carry no energy. Boundary vertices
      // keep their term: their tensors miss the boundary edges' creases (beta = 0 there), but
      // they are the same smooth function of the positions on both meshes, so preserving them
      // is meaningful and the energy is still zero at the identity.
      if (!(w > 0)) continue;
      terms.push_back(v);
      term_weights.push_back(w);
    }
    std::vector<CurvatureStencil> stencils = BuildStencils(reference, terms, regions);
    int added = 0;
    for (size_t t = 0; t < terms.size(); ++t) {
      const int v = terms[t];
      const double w = term_weights[t];
      CurvatureStencil stencil = std::move(stencils[t]);
      VertexTarget target;
      target.target = given ? Eigen::Vector2d((*given)[2 * v], (*given)[2 * v + 1])
                            : Eigen::Vector2d(rest.kappa1[v], rest.kappa2[v]);
      if (upper) {
        target.upper = Eigen::Vector2d((*upper)[2 * v], (*upper)[2 * v + 1]);
        target.interval = true;
      }
      std::vector<double*> blocks;
      blocks.reserve(stencil.vertices.size());
      for (int g : stencil.vertices) blocks.push_back(context.positions + 3 * g);
      const int term = shared ? shared->Add(stencil, target, std::sqrt(w), umbilic_, cylindric_) : -1;
      problem->AddResidualBlock(
          new CurvatureCost(std::move(stencil), target, std::sqrt(w), umbilic_, cylindric_, shared, term),
          nullptr, blocks);
      ++added;
    }
    if (shared) {
      shared->Finish();
      context.cache->Register(shared);
    }
    return added;
  }

 private:
  // The stencils of `vertices`, built on two threads: they only read the mesh, and for a
  // large region scale they are most of the problem's set-up. Ceres' AddResidualBlock, which
  // is not thread safe, stays on the caller's thread.
  static std::vector<CurvatureStencil> BuildStencils(const Mesh& mesh, const std::vector<int>& vertices,
                                                     const std::vector<std::vector<int>>& regions) {
    std::vector<CurvatureStencil> stencils(vertices.size());
    auto build = [&](size_t begin, size_t end) {
      for (size_t t = begin; t < end; ++t) {
        stencils[t] = BuildCurvatureStencil(mesh, vertices[t], regions[static_cast<size_t>(vertices[t])]);
      }
    };
    const size_t half = vertices.size() / 2;
    if (half < 512) {
      build(0, vertices.size());
      return stencils;
    }
    std::exception_ptr failure;
    std::thread second([&] {
      try {
        build(half, vertices.size());
      } catch (...) {
        failure = std::current_exception();
      }
    });
    try {
      build(0, half);
    } catch (...) {
      second.join();
      throw;
    }
    second.join();
    if (failure) std::rethrow_exception(failure);
    return stencils;
  }

  double weight_;
  double scale_;
  UmbilicDerivative umbilic_;
  CylindricDerivative cylindric_;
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
      "targets, points or intervals (upper_targets_per_element: the distance to the interval, "
      "zero inside). Analytic derivatives by the three cases of Appendix A.1.2. Scale invariant.";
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
  umbilic.choices = {"tangent_average", "mean_curvature"};
  descriptor.parameters.push_back(umbilic);
  ParameterSpec cylindric;
  cylindric.name = "cylindric_derivative";
  cylindric.type = ParameterType::kString;
  cylindric.default_value = std::string("trace");
  cylindric.unit = "";
  cylindric.tooltip = "Derivative of the vanishing curvature at cylindric points (A.1.2 case 2): "
                      "\"trace\" is eq. A.5 (adds the normal eigenvalue's derivative), "
                      "\"rotated_vector\" the derivative of the value actually computed.";
  cylindric.choices = {"trace", "rotated_vector"};
  descriptor.parameters.push_back(cylindric);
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
    const std::string& cylindric_mode = GetString(values, "cylindric_derivative");
    CylindricDerivative cylindric;
    if (cylindric_mode == "trace") {
      cylindric = CylindricDerivative::kTrace;
    } else if (cylindric_mode == "rotated_vector") {
      cylindric = CylindricDerivative::kRotatedVector;
    } else {
      throw Error(kId, "cylindric_derivative must be \"trace\" or \"rotated_vector\", got \"" +
                           cylindric_mode + "\"");
    }
    return std::make_unique<CurvatureEnergy>(GetDouble(values, "weight"),
                                             GetDouble(values, "scale"), umbilic, cylindric);
  };
  registrar.AddEnergyBlock(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("energy_curvature", formwork::Register)
