// SPDX-License-Identifier: MIT
// Checks and small helpers every energy block needs, shared by the built-in plugins and
// available to plugins written outside the source tree.
#pragma once

#include <ceres/evaluation_callback.h>

#include <atomic>
#include <memory>
#include <vector>

#include "formwork/energy_block.h"
#include "formwork/mesh.h"

namespace formwork {

/// Throws formwork::Error (owner `id`) unless `context.vertex_weights` is absent or holds
/// `num_vertices` finite values >= 0. Call it before adding residuals, so that bad input
/// leaves the problem untouched.
void CheckVertexWeights(const char* id, const EnergyContext& context, int num_vertices);

/// The adaptive weight of a per-face term: the mean of the weights of face `face`'s three
/// vertices (the EnergyContext contract), or 1 without per-vertex weights.
double FaceVertexWeight(const EnergyContext& context, const FaceIndices& faces, int face);

/// Quantities that many residual blocks of one energy share at an evaluation point (face
/// normals and areas, dihedral angles, curvature tensors, with their derivatives), computed by
/// an EvaluationCache once per point instead of once per residual block.
///
/// The cache calls Begin() once, then every pass in order; pass p + 1 may read what pass p
/// wrote. Within a pass, Compute() runs concurrently on disjoint item ranges that together
/// cover [0, pass_size(pass)), so items must not write shared state. Implementations read the
/// positions from the energy's parameter blocks (EnergyContext::positions) and must leave the
/// cost functions able to tell whether what they find is current: a cost function evaluated
/// outside a cache refresh (Ceres' GradientChecker, a point the cache was not told about)
/// must compute its residual itself, so the usual way is to snapshot the positions in Begin()
/// and let each cost function compare its parameters with the snapshot.
class SharedQuantities {
 public:
  virtual ~SharedQuantities() = default;
  virtual int num_passes() const = 0;
  virtual int pass_size(int pass) const = 0;
  /// Serial preparation of a refresh; `jacobians` says whether derivatives are wanted.
  virtual void Begin(bool jacobians) = 0;
  /// Items [begin, end) of pass `pass`.
  virtual void Compute(int pass, int begin, int end, bool jacobians) = 0;

  /// Bookkeeping for tests and benchmarks: cost functions count the evaluations they answered
  /// from the shared quantities (hits) and those they computed themselves (misses).
  void CountHit() const { hits_.fetch_add(1, std::memory_order_relaxed); }
  void CountMiss() const { misses_.fetch_add(1, std::memory_order_relaxed); }
  long hits() const { return hits_.load(std::memory_order_relaxed); }
  long misses() const { return misses_.load(std::memory_order_relaxed); }

 private:
  mutable std::atomic<long> hits_{0};
  mutable std::atomic<long> misses_{0};
};

/// The per-evaluation cache of one ceres::Problem: set it as the problem's
/// `ceres::Problem::Options::evaluation_callback` and pass it to energies in
/// EnergyContext::cache. Before every evaluation (Ceres' minimizers and Problem::Evaluate, and
/// Gauss-Newton's own evaluator, which runs the callback before each residual pass, line-search
/// trial points included), PrepareForEvaluation recomputes every registered SharedQuantities
/// on `num_threads` threads, unless Ceres says the point is the one last prepared and the
/// derivatives it asks for are already there. Not copyable; must outlive the problem's
/// evaluations.
class EvaluationCache final : public ceres::EvaluationCallback {
 public:
  explicit EvaluationCache(int num_threads = 2);
  EvaluationCache(const EvaluationCache&) = delete;
  EvaluationCache& operator=(const EvaluationCache&) = delete;

  /// Adds `quantities` (kept alive by the cache) to every later refresh. Call while building
  /// the problem, not during a solve.
  void Register(std::shared_ptr<SharedQuantities> quantities);

  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override;

  int num_threads() const { return num_threads_; }
  void set_num_threads(int num_threads);
  /// How many refreshes ran (with and without derivatives), for tests and benchmarks.
  long refreshes() const { return refreshes_; }
  long jacobian_refreshes() const { return jacobian_refreshes_; }
  /// Summed over the registered quantities (see SharedQuantities::CountHit).
  long hits() const;
  long misses() const;
  bool empty() const { return quantities_.empty(); }

 private:
  void Refresh(bool jacobians);

  std::vector<std::shared_ptr<SharedQuantities>> quantities_;
  int num_threads_ = 1;
  bool prepared_ = false;       // a refresh has run since the last new point
  bool has_jacobians_ = false;  // ... and it computed derivatives
  long refreshes_ = 0;
  long jacobian_refreshes_ = 0;
};

}  // namespace formwork
