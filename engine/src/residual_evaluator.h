// SPDX-License-Identifier: MIT
// The Gauss-Newton minimizer's own evaluator: it enumerates a ceres::Problem's residual blocks
// once, fixes the sparsity pattern of J^T J once, and then, per evaluation, calls the cost
// functions directly on several threads and accumulates F, J^T f and J^T J straight into
// preallocated arrays. J itself is never stored.
//
// Why not ceres::Problem::Evaluate: it builds a new Program and Evaluator on every call (the
// Ceres docs say it is not meant for tight loops) and hands back a freshly allocated CRSMatrix
// (on a 37k-vertex mesh with the incircle conformal energy J has ~13M entries, ~150 MB), which
// CHOLMOD must then multiply out into J^T J with a pattern it recomputes every time.
// Internal to the engine.
#pragma once

#include <ceres/problem.h>

#include <exception>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "solver_internal.h"

namespace ceres {
class CostFunction;
class LossFunction;
class Manifold;
}  // namespace ceres

namespace formwork {
namespace internal {

class ResidualEvaluator {
 public:
  /// Enumerates every residual block of `problem` and every free block of `free` (which must
  /// describe the same problem and outlive the evaluator). The columns of J, J^T f and J^T J
  /// are the tangent coordinates of `free`, in its order. Evaluations use `num_threads`
  /// threads (>= 1), each over a fixed, contiguous range of residual blocks, so the sums are
  /// deterministic for a given thread count.
  /// `pattern_ready` (optional) is called once, during construction, as soon as the pattern
  /// accessors below are final and before the rest of the set-up (where each residual block's
  /// Jacobian lands in J^T J), so that the caller can start work that needs only the pattern,
  /// such as the symbolic analysis of J^T J, on another thread.
  ResidualEvaluator(ceres::Problem& problem, const FreeParameters& free, int num_threads,
                    const std::function<void(const ResidualEvaluator&)>& pattern_ready = {});

  /// Pattern of the upper triangle of J^T J in compressed-column form (CHOLMOD's stype = 1):
  /// `column_starts()` has num_columns() + 1 entries, the row indices of each column are sorted
  /// ascending and always include the diagonal. Fixed for the life of the evaluator.
  int num_columns() const { return num_columns_; }
  const std::vector<int>& column_starts() const { return column_starts_; }
  const std::vector<int>& row_indices() const { return row_indices_; }
  /// The first column of each free parameter block, then num_columns().
  const std::vector<int>& block_starts() const { return block_starts_; }

  /// F = sum r^2 (twice Ceres' cost, loss functions applied as Ceres does) at the blocks'
  /// current values; +infinity if a cost function returns false or anything is not finite.
  /// Runs the problem's EvaluationCallback first (new point, no Jacobians).
  double Energy();

  /// What a full evaluation produced.
  struct NormalEquations {
    double energy = 0.0;           ///< F = sum r^2
    std::vector<double> gradient;  ///< J^T f, num_columns() entries (half the gradient of F)
    std::vector<double> jtj;       ///< J^T J on the pattern above (row_indices().size() values)
    double evaluate_seconds = 0.0;  ///< wall seconds in cost functions (and loss, manifolds)
    double assemble_seconds = 0.0;  ///< wall seconds forming J^T f and J^T J
  };
  /// F, J^T f and J^T J at the blocks' current values into `out` (whose vectors are reused).
  /// Returns false if a cost function refuses the point or a residual or Jacobian entry is
  /// not finite. Runs the problem's EvaluationCallback first (new point, with Jacobians).
  bool Evaluate(NormalEquations* out);

  /// Sets the groups GroupEnergies() reports (resolved to block indices once, here). Throws
  /// formwork::Error if a group names a residual block that is not in the problem.
  void SetGroups(const std::vector<NamedResidualGroup>& groups);
  /// sum r^2 (loss applied) over each group's residual blocks as measured by the LAST Energy()
  /// or Evaluate() call, which must have succeeded; in SetGroups' order.
  std::vector<std::pair<std::string, double>> GroupEnergies() const;

 private:
  struct ParameterRef {
    const double* values;  // the block's own memory
    int ambient_size;
    int tangent_size;      // 0 for a constant block: no Jacobian is requested
    int column;            // first column of the block in J; -1 if constant
    int free_index;        // index into free_ (manifold cache); -1 if constant
  };
  struct Block {
    const ceres::CostFunction* cost;
    const ceres::LossFunction* loss;
    int num_residuals;
    int first_parameter;  // into parameters_
    int num_parameters;
    int first_offset;     // into pair_offsets_: one int per column of each (a <= b) pair
    double work;          // relative cost, to balance the threads' ranges
  };
  // Per-thread state: scratch for one residual block, and (threads > 0) private accumulators.
  struct Workspace {
    std::vector<double> residuals;
    std::vector<double> uncorrected;  // residuals before the loss correction
    std::vector<double> ambient;      // the cost function's Jacobians, per parameter block
    std::vector<double> tangent;      // after the manifold's Plus Jacobian
    std::vector<const double*> parameters;
    std::vector<double*> jacobians;
    std::vector<double> gradient;
    std::vector<double> jtj;
    double energy = 0.0;
    double assemble_seconds = 0.0;
    double total_seconds = 0.0;
    bool ok = true;
    std::exception_ptr error;
  };

  void Prepare(bool jacobians);
  // Evaluates blocks [begin, end) into `ws`. `normal` false: residuals only.
  void Run(int begin, int end, bool normal, Workspace* ws);
  void RunAll(bool normal);
  void UpdatePlusJacobians();

  ceres::Problem& problem_;
  const FreeParameters& free_;
  int num_columns_ = 0;
  std::vector<int> column_starts_;
  std::vector<int> row_indices_;
  std::vector<int> block_starts_;

  std::vector<Block> blocks_;
  std::vector<ParameterRef> parameters_;
  std::vector<int> pair_offsets_;
  std::vector<ceres::ResidualBlockId> ids_;
  std::vector<double> block_energies_;  // sum r^2 of each block at the last evaluation
  std::vector<std::string> group_names_;
  std::vector<std::vector<int>> group_blocks_;

  // Free blocks with a Manifold: their Plus Jacobians (ambient x tangent, row-major), updated
  // once per evaluation rather than once per residual block that uses them.
  std::vector<const ceres::Manifold*> manifolds_;  // per free block, null if none
  std::vector<int> plus_jacobian_offsets_;         // per free block, into plus_jacobians_
  std::vector<double> plus_jacobians_;
  // Per free block with a Manifold, whether its Plus Jacobian at the current point just picks
  // ambient coordinates (a SubsetManifold: each column one 1, the rest 0); then, at
  // plus_jacobian_offsets_ (one per tangent column), the ambient coordinate each column picks,
  // so that the tangent Jacobian is a copy of columns rather than a product.
  std::vector<char> plus_is_selection_;
  std::vector<int> plus_selection_;
  bool any_manifold_ = false;

  std::vector<int> thread_ranges_;  // num_threads + 1 block indices
  std::vector<Workspace> workspaces_;
  NormalEquations* target_ = nullptr;  // where workspace 0 writes during Evaluate
};

}  // namespace internal
}  // namespace formwork
