// SPDX-License-Identifier: MIT
// An inexact solve of the Gauss-Newton normal equations (J^T J) d = rhs: conjugate gradients on
// the fully assembled J^T J, preconditioned by the Cholesky factor of its sparsified copy
// (sparsified_preconditioner.h), stopped at the relative residual
// |J^T J d - rhs| <= tolerance |rhs|. Started at d = 0 on a positive definite matrix, every CG
// iterate d satisfies rhs^T d > 0, so with rhs = -J^T f the step is a descent direction of F
// and the thesis's line search (2.2.3 item 5) applies unchanged. Internal to the engine.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sparsified_preconditioner.h"

namespace formwork {
namespace internal {

class SparsifiedCgNormalEquations {
 public:
  /// `tolerance` in (0, 1) is the relative residual CG must reach within `max_iterations`
  /// (>= 1) iterations. `num_threads` as for CholmodNormalEquations.
  SparsifiedCgNormalEquations(double tolerance, int max_iterations, int num_threads = 2);

  /// The pattern of J^T J and its blocks as CholmodNormalEquations::SetPattern takes them, and
  /// the block pairs the preconditioner keeps (NarrowStencilBlockPairs). Copied.
  void SetPattern(int n, const std::vector<int>& column_starts, const std::vector<int>& row_indices,
                  const std::vector<int>& block_starts,
                  const std::vector<std::pair<int, int>>& kept_pairs);

  struct Result {
    bool converged = false;          ///< |A d - rhs| <= tolerance |rhs| within the budget
    std::string error;               ///< why not, when !converged
    int iterations = 0;              ///< CG iterations done (each one product, one B^-1 solve)
    double relative_residual = 0.0;  ///< |A d - rhs| / |rhs| of the last iterate
    double seconds = 0.0;            ///< wall: the preconditioner's factorization and the CG
    double preconditioner_seconds = 0.0;  ///< of which forming and factorizing B
  };
  /// Solves J^T J d = rhs inexactly for `solution` (n entries), with `values` J^T J on the
  /// pattern. `solution` is written only when the result converged; otherwise the caller
  /// solves exactly.
  Result Solve(const double* values, const double* rhs, double* solution);

  /// y = A x for the symmetric A stored as its upper triangle on the pattern (n entries each).
  void Multiply(const double* values, const double* x, double* y) const;

 private:
  double tolerance_;
  int max_iterations_;
  SparsifiedPreconditioner preconditioner_;
  int n_ = 0;
  std::vector<int> column_starts_;
  std::vector<int> row_indices_;
  std::vector<double> r_, z_, p_, q_, x_;
};

}  // namespace internal
}  // namespace formwork
