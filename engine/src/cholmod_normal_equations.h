// SPDX-License-Identifier: MIT
// Solves the Gauss-Newton normal equations (J^T J) d = b with CHOLMOD's supernodal Cholesky.
// The caller assembles J^T J itself, on a sparsity pattern fixed for the whole solve
// (residual_evaluator.h), so the symbolic analysis (fill-reducing ordering and supernode
// structure) is done once, as DEPENDENCIES.md and thesis 2.2.3 item 4 advise: every later
// Gauss-Newton iteration pays only for the numeric factorization and the solves.
// Internal to the engine (CHOLMOD is a private dependency).
#pragma once

#include <string>
#include <vector>

#include <cholmod.h>

namespace formwork {
namespace internal {

class CholmodNormalEquations {
 public:
  /// `num_threads` is what the BLAS under CHOLMOD may use during factorizations (OpenBLAS).
  explicit CholmodNormalEquations(int num_threads = 2);
  ~CholmodNormalEquations();
  CholmodNormalEquations(const CholmodNormalEquations&) = delete;
  CholmodNormalEquations& operator=(const CholmodNormalEquations&) = delete;

  /// The pattern of the upper triangle of J^T J, n x n in compressed columns with sorted row
  /// indices that include every diagonal entry. `block_starts` (optional) gives the first
  /// column of each parameter block and n last: columns of one block share their pattern,
  /// which lets the fill-reducing ordering work on the much smaller block graph. Copied;
  /// discards any previous analysis.
  void SetPattern(int n, const std::vector<int>& column_starts,
                  const std::vector<int>& row_indices,
                  const std::vector<int>& block_starts = {});

  struct Result {
    bool ok = false;
    std::string error;              ///< why it failed, when !ok
    double regularization = 0.0;    ///< lambda of (J^T J + lambda I) actually factorized
    double factor_seconds = 0.0;    ///< analysis (if any) + factorization + solves
  };

  /// Solves (J^T J + lambda I) d = rhs for d, with `values` the entries of J^T J on the
  /// pattern of SetPattern, lambda = 0 unless the factorization fails (J rank deficient); then
  /// lambda grows from 1e-12 to 1e-6 times max diag(J^T J). `rhs` and `solution` have n
  /// entries. Returns a Result with ok = false if no lambda gives a finite solution.
  Result Solve(const double* values, const double* rhs, double* solution);

  int symbolic_factorizations() const { return symbolic_factorizations_; }
  int numeric_factorizations() const { return numeric_factorizations_; }

 private:
  /// Below this many parameter blocks CHOLMOD's default ordering (AMD) is used.
  static constexpr int kMinBlocksForMetis = 2000;

  cholmod_factor* Analyze(cholmod_sparse* jtj);

  cholmod_common common_;
  cholmod_factor* factor_ = nullptr;
  int n_ = 0;
  std::vector<int> column_starts_;
  std::vector<int> row_indices_;
  std::vector<int> block_starts_;
  int num_threads_ = 1;
  int symbolic_factorizations_ = 0;
  int numeric_factorizations_ = 0;
};

}  // namespace internal
}  // namespace formwork
