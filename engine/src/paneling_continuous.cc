// SPDX-License-Identifier: MIT
// The continuous step of paneling (thesis 4.3.1): with the depot and assignments fixed,
// Gauss-Newton on E = a_fit E_fit + a_div E_div + a_kink E_kink + a_fair E_fair + a_cen E_cen
// (4.2 to 4.7) over the mold shapes m_k, the rigid motions T_i and the sample displacements
// d_l (c_l = c'_l + d_l n'_l). E_fit measures the distance to F along n'_l: d_l itself, the
// distance to the tangent plane of F at c'_l (F's closest point is used for the reports).
// The closest-point terms are differentiated by central differences (Ceres' numeric
// differentiation); the others are linear with exact Jacobians.
#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "formwork/error.h"
#include "formwork/solver.h"
#include "paneling_state.h"
#include "paneling_thresholds.h"

namespace formwork::paneling {
namespace {

// The unknowns of one panel: the motion (omega, t) about its pivot applied after its frame at
// the start of the step, its mold's shared shape part and its own placement part.
struct PanelUnknowns {
  const PanelType* type = nullptr;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  int num_mold = 0, num_placement = 0;
  double* pose = nullptr;          // 6 entries, zero at the start of the step
  double* mold_shape = nullptr;    // num_mold entries (shared by the mold's panels)
  double* placement = nullptr;     // num_placement entries

  // The placement for the given parameter pointers.
  bool Evaluate(const double* pose_values, const double* mold_values, const double* placement_values,
                PanelPlacement* out) const {
    const Eigen::Vector3d omega(pose_values[0], pose_values[1], pose_values[2]);
    const double angle = omega.norm();
    const Eigen::Matrix3d rotation =
        angle > 0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    motion.linear() = rotation;
    motion.translation() = pivot - rotation * pivot + Eigen::Vector3d(pose_values[3], pose_values[4], pose_values[5]);
    out->frame = motion * base;
    out->shape.resize(num_mold + num_placement);
    for (int k = 0; k < num_mold; ++k) out->shape[k] = mold_values[k];
    for (int k = 0; k < num_placement; ++k) out->shape[num_mold + k] = placement_values[k];
    return type->IsValidShape(out->shape);
  }
};

// Where each panel's blocks sit in a residual's parameter list.
struct PanelSlots {
  const PanelUnknowns* panel = nullptr;
  int pose = -1, mold = -1, placement = -1;
};

class BlockList {
 public:
  int Add(double* block, int size) {
    for (size_t k = 0; k < blocks_.size(); ++k) {
      if (blocks_[k] == block) return static_cast<int>(k);
    }
    blocks_.push_back(block);
    sizes_.push_back(size);
    return static_cast<int>(blocks_.size()) - 1;
  }
  PanelSlots AddPanel(PanelUnknowns& panel, double* mold_shape) {
    PanelSlots slots;
    slots.panel = &panel;
    slots.pose = Add(panel.pose, 6);
    if (panel.num_mold > 0) slots.mold = Add(mold_shape, panel.num_mold);
    if (panel.num_placement > 0) slots.placement = Add(panel.placement, panel.num_placement);
    return slots;
  }
  const std::vector<double*>& blocks() const { return blocks_; }
  const std::vector<int>& sizes() const { return sizes_; }

 private:
  std::vector<double*> blocks_;
  std::vector<int> sizes_;
};

bool Foot(const PanelSlots& slots, double const* const* parameters, const Eigen::Vector3d& c,
          const Eigen::Vector3d& side, Eigen::Vector3d* point, Eigen::Vector3d* normal) {
  PanelPlacement placement;
  const double* mold = slots.mold >= 0 ? parameters[slots.mold] : nullptr;
  const double* place = slots.placement >= 0 ? parameters[slots.placement] : nullptr;
  if (!slots.panel->Evaluate(parameters[slots.pose], mold, place, &placement)) return false;
  try {
    const SurfacePoint foot = slots.panel->type->ClosestPoint(placement.shape, placement.frame.inverse() * c);
    *point = placement.frame * foot.point;
    *normal = placement.frame.linear() * foot.normal;
  } catch (const Error&) {
    return false;
  }
  if (normal->dot(side) < 0) *normal = -*normal;
  return point->allFinite() && normal->allFinite();
}

// sqrt(a_div) (c_l - x_i(l)), parameters: d_l, then panel i's blocks.
struct DivergenceResidual {
  Eigen::Vector3d rest, normal;
  PanelSlots slots;
  double scale;
  bool operator()(double const* const* parameters, double* residuals) const {
    const Eigen::Vector3d c = rest + parameters[0][0] * normal;
    Eigen::Vector3d x, n;
    if (!Foot(slots, parameters, c, normal, &x, &n)) return false;
    Eigen::Map<Eigen::Vector3d> out(residuals);
    out = scale * (c - x);
    return true;
  }
};

// sqrt(a_kink) (n(x_i(l)) - n(x_j(l))), parameters: d_l, then the blocks of panels i and j.
struct KinkResidual {
  Eigen::Vector3d rest, normal;
  PanelSlots first, second;
  double scale;
  bool operator()(double const* const* parameters, double* residuals) const {
    const Eigen::Vector3d c = rest + parameters[0][0] * normal;
    Eigen::Vector3d x1, n1, x2, n2;
    if (!Foot(first, parameters, c, normal, &x1, &n1) || !Foot(second, parameters, c, normal, &x2, &n2)) return false;
    Eigen::Map<Eigen::Vector3d> out(residuals);
    out = scale * (n1 - n2);
    return true;
  }
};

// sqrt(a_cen) (b_i - p_i) (4.6): the part of b_i - o_i orthogonal to the mold normal at the
// centre o_i of the aligned mold. Parameters: pose_i, then d of the segment's samples.
struct CenteringResidual {
  const PanelUnknowns* panel;
  Eigen::MatrixX3d rest, normals;
  double scale;
  bool operator()(double const* const* parameters, double* residuals) const {
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (Eigen::Index k = 0; k < rest.rows(); ++k) {
      b += rest.row(k).transpose() + parameters[1 + k][0] * normals.row(k).transpose();
    }
    b /= static_cast<double>(rest.rows());
    const double* p = parameters[0];
    const Eigen::Vector3d omega(p[0], p[1], p[2]);
    const double angle = omega.norm();
    const Eigen::Matrix3d rotation =
        angle > 0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d origin =
        rotation * (panel->base.translation() - panel->pivot) + panel->pivot + Eigen::Vector3d(p[3], p[4], p[5]);
    const Eigen::Vector3d axis = rotation * panel->base.linear().col(2);
    const Eigen::Vector3d offset = b - origin;
    Eigen::Map<Eigen::Vector3d> out(residuals);
    out = scale * (offset - axis.dot(offset) * axis);
    return true;
  }
};

// sqrt(w) (omega, t): a proximal term on one panel's motion during the step, which is zero at
// the step's start. The rigid motions have directions the energy does not see (a plane slid or
// spun in its own plane, a cylinder slid along its axis, a torus spun about its axis), so J has
// exactly zero singular values; the normal equations then factorize only thanks to the
// rounding of the numeric derivatives and give steps of arbitrary length along those
// directions, which the line search shortens together with the useful part of the step
// (alpha ~ 1e-5 and no progress, measured on the hypar of tests/paneling). A weight far below
// the energy's curvature in every direction it sees restores full rank, as the thesis adds
// "a very small contribution ... for regularization" to the deformation energies (Fig. 3.3).
// (Automatic derivatives: the residual is linear, but no hand-written Jacobian to check.)
struct MotionRegularization {
  double scale;
  template <typename T>
  bool operator()(const T* pose, T* residuals) const {
    for (int k = 0; k < 6; ++k) residuals[k] = scale * pose[k];
    return true;
  }
};

// The proximal weight relative to alpha_div: a 1 cm motion adds 1e-6 alpha_div 1e-4 to E,
// against alpha_div times squared divergences of millimetres per sample.
constexpr double kMotionRegularization = 1e-6;

// sqrt(a) d_l and sqrt(a) (d_a - d_b): exact linear residuals.
class FitResidual final : public ceres::SizedCostFunction<1, 1> {
 public:
  explicit FitResidual(double scale) : scale_(scale) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    residuals[0] = scale_ * parameters[0][0];
    if (jacobians && jacobians[0]) jacobians[0][0] = scale_;
    return true;
  }

 private:
  double scale_;
};

class FairResidual final : public ceres::SizedCostFunction<1, 1, 1> {
 public:
  explicit FairResidual(double scale) : scale_(scale) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    residuals[0] = scale_ * (parameters[0][0] - parameters[1][0]);
    if (jacobians) {
      if (jacobians[0]) jacobians[0][0] = scale_;
      if (jacobians[1]) jacobians[1][0] = -scale_;
    }
    return true;
  }

 private:
  double scale_;
};

template <typename Functor>
ceres::CostFunction* NumericCost(Functor* functor, const BlockList& blocks, int num_residuals) {
  auto* cost = new ceres::DynamicNumericDiffCostFunction<Functor, ceres::CENTRAL>(functor);
  for (int size : blocks.sizes()) cost->AddParameterBlock(size);
  cost->SetNumResiduals(num_residuals);
  return cost;
}

}  // namespace

PanelingStepReport ContinuousStep(State& state, int max_iterations) {
  const auto start = std::chrono::steady_clock::now();
  PanelingStepReport report;
  report.stage = "continuous";
  const CurveNetwork& network = state.network;
  const PanelingWeights& w = state.global_weights;
  const int num_panels = state.num_segments();
  const int num_samples = network.num_samples();

  // Every unknown of the step lives in one buffer: [deviations d | 6 pose entries per panel |
  // each mold's shared shape | each panel's placement]. The solver numbers its columns by block
  // address (ceres::Problem::GetParameterBlocks), so blocks in separate heap allocations would
  // be numbered differently from one run to the next in the same process, and the
  // factorization's rounding, hence the iterates, with them.
  std::vector<int> mold_sizes(state.molds.size()), placement_sizes(num_panels);
  size_t total = static_cast<size_t>(num_samples) + 6 * static_cast<size_t>(num_panels);
  for (size_t k = 0; k < state.molds.size(); ++k) {
    const Mold& mold = state.molds[k];
    mold_sizes[k] = static_cast<int>(mold.shape.size()) - state.types[mold.type].type->num_placement_parameters();
    total += static_cast<size_t>(mold_sizes[k]);
  }
  for (int i = 0; i < num_panels; ++i) {
    placement_sizes[i] = state.TypeOf(i).num_placement_parameters();
    total += static_cast<size_t>(placement_sizes[i]);
  }
  std::vector<double> unknowns_storage(total, 0.0);
  double* next = unknowns_storage.data();
  double* const d = next;
  std::copy(state.d.data(), state.d.data() + num_samples, d);
  next += num_samples;
  std::vector<PanelUnknowns> panels(num_panels);
  for (int i = 0; i < num_panels; ++i, next += 6) panels[i].pose = next;
  std::vector<double*> mold_shapes(state.molds.size());
  for (size_t k = 0; k < state.molds.size(); ++k) {
    mold_shapes[k] = next;
    std::copy(state.molds[k].shape.data(), state.molds[k].shape.data() + mold_sizes[k], next);
    next += mold_sizes[k];
  }
  for (int i = 0; i < num_panels; ++i) {
    const Panel& panel = state.panels[i];
    PanelUnknowns& unknowns = panels[i];
    unknowns.type = &state.TypeOf(i);
    unknowns.base = panel.placement.frame;
    unknowns.pivot = state.Geometry(i).barycenter;
    unknowns.num_placement = placement_sizes[i];
    unknowns.num_mold = static_cast<int>(panel.placement.shape.size()) - unknowns.num_placement;
    unknowns.mold_shape = mold_shapes[panel.mold];
    // A reused mold shares its shape; each panel starts from the mold's shared part.
    unknowns.placement = next;
    std::copy(panel.placement.shape.data() + unknowns.num_mold,
              panel.placement.shape.data() + panel.placement.shape.size(), next);
    next += unknowns.num_placement;
  }

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<NamedResidualGroup> groups = {{"fit", {}}, {"divergence", {}}, {"kink", {}}, {"fairness", {}}, {"centering", {}}};
  const double s_fit = std::sqrt(w.fit), s_div = std::sqrt(w.div), s_kink = std::sqrt(w.kink),
               s_fair = std::sqrt(w.fair), s_cen = std::sqrt(w.cen);
  for (int l = 0; l < num_samples; ++l) {
    groups[0].residual_blocks.push_back(problem.AddResidualBlock(new FitResidual(s_fit), nullptr, &d[l]));
    const Eigen::Vector3d rest = network.rest.row(l).transpose(), normal = network.normals.row(l).transpose();
    const std::vector<int>& adjacent = network.sample_segments[l];
    for (int i : adjacent) {
      BlockList blocks;
      blocks.Add(&d[l], 1);
      const PanelSlots slots = blocks.AddPanel(panels[i], panels[i].mold_shape);
      auto* functor = new DivergenceResidual{rest, normal, slots, s_div};
      groups[1].residual_blocks.push_back(problem.AddResidualBlock(NumericCost(functor, blocks, 3), nullptr, blocks.blocks()));
    }
    for (size_t a = 0; a < adjacent.size(); ++a) {
      for (size_t b = a + 1; b < adjacent.size(); ++b) {
        if (state.creases.Across(l, a, b)) continue;  // a crease: no kink energy (4.4, Fig. 4.18)
        BlockList blocks;
        blocks.Add(&d[l], 1);
        const PanelSlots first = blocks.AddPanel(panels[adjacent[a]], panels[adjacent[a]].mold_shape);
        const PanelSlots second = blocks.AddPanel(panels[adjacent[b]], panels[adjacent[b]].mold_shape);
        auto* functor = new KinkResidual{rest, normal, first, second, s_kink};
        groups[2].residual_blocks.push_back(problem.AddResidualBlock(NumericCost(functor, blocks, 3), nullptr, blocks.blocks()));
      }
    }
  }
  for (const auto& edge : network.edges) {
    groups[3].residual_blocks.push_back(problem.AddResidualBlock(new FairResidual(s_fair), nullptr, &d[edge[0]], &d[edge[1]]));
  }
  std::vector<ceres::ResidualBlockId> regularization;
  const double s_motion = std::sqrt(kMotionRegularization * w.div);
  for (int i = 0; i < num_panels; ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<MotionRegularization, 6, 6>(new MotionRegularization{s_motion});
    regularization.push_back(problem.AddResidualBlock(cost, nullptr, panels[i].pose));
  }
  groups.push_back({"motion regularization", regularization});
  if (w.cen > 0) {
    for (int i = 0; i < num_panels; ++i) {
      if (!panels[i].type->uses_centering()) continue;
      const std::vector<int>& loop = network.segment_loops[i];
      BlockList blocks;
      blocks.Add(panels[i].pose, 6);
      auto* functor = new CenteringResidual{&panels[i], Eigen::MatrixX3d(loop.size(), 3), Eigen::MatrixX3d(loop.size(), 3), s_cen};
      for (size_t k = 0; k < loop.size(); ++k) {
        functor->rest.row(k) = network.rest.row(loop[k]);
        functor->normals.row(k) = network.normals.row(loop[k]);
        blocks.Add(&d[loop[k]], 1);
      }
      groups[4].residual_blocks.push_back(problem.AddResidualBlock(NumericCost(functor, blocks, 3), nullptr, blocks.blocks()));
    }
  }

  BoundDeviations(state, d, &problem);  // per-sample deviation thresholds, if any

  SolverOptions options;
  options.max_iterations = max_iterations;
  options.num_threads = state.num_threads;
  options.function_tolerance = 1e-6;
  options.gradient_tolerance = 1e-10;
  options.reuse_factorization = false;
  const SolverSummary summary = Solve(problem, options, groups);
  report.energy_before = summary.initial_cost;
  report.energy_after = summary.final_cost;
  report.solver_iterations = summary.iterations;

  // Write the unknowns back: frames, mold shapes, placements.
  std::copy(d, d + num_samples, state.d.data());
  for (size_t k = 0; k < state.molds.size(); ++k) {
    Mold& mold = state.molds[k];
    for (int j = 0; j < mold_sizes[k]; ++j) mold.shape[j] = mold_shapes[k][j];
  }
  for (int i = 0; i < num_panels; ++i) {
    PanelPlacement placement;
    const PanelUnknowns& unknowns = panels[i];
    unknowns.Evaluate(unknowns.pose, unknowns.mold_shape, unknowns.placement, &placement);
    state.panels[i].placement = placement;
  }
  report.cost = state.TotalCost();
  report.molds = state.UsedMolds();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace formwork::paneling
