// SPDX-License-Identifier: MIT
// Solves the Gauss-Newton normal equations (J^T J) d = b with CHOLMOD's supernodal Cholesky,
// keeping the symbolic analysis (fill-reducing ordering and supernode structure) for as long as
// the sparsity pattern of J stays the same, as DEPENDENCIES.md and thesis 2.2.3 item 4 advise:
// every later Gauss-Newton iteration then pays only for the numeric factorization.
// Internal to the engine (CHOLMOD is a private dependency).
#pragma once

#include <ceres/crs_matrix.h>

#include <string>
#include <vector>

#include <cholmod.h>

namespace formwork {
namespace internal {

class CholmodNormalEquations {
 public:
  CholmodNormalEquations();
  ~CholmodNormalEquations();
  CholmodNormalEquations(const CholmodNormalEquations&) = delete;
  CholmodNormalEquations& operator=(const CholmodNormalEquations&) = delete;

  struct Result {
    bool ok = false;
    std::string error;              ///< why it failed, when !ok
    double regularization = 0.0;    ///< lambda of (J^T J + lambda I) actually factorized
    double assemble_seconds = 0.0;  ///< forming J^T J
    double factor_seconds = 0.0;    ///< analysis (if any) + factorization + solves
  };

  /// Forms J^T J and solves (J^T J + lambda I) d = rhs for d, with lambda = 0 unless the factorization fails
  /// (J rank deficient); then lambda grows from 1e-12 to 1e-6 times max diag(J^T J).
  /// `jacobian` is num_rows x num_cols; `rhs` and `solution` have num_cols entries.
  /// Returns a Result with ok = false if no lambda gives a finite solution.
  Result Solve(const ceres::CRSMatrix& jacobian, const double* rhs, double* solution);

  int symbolic_factorizations() const { return symbolic_factorizations_; }
  int numeric_factorizations() const { return numeric_factorizations_; }

 private:
  bool SamePattern(const ceres::CRSMatrix& jacobian) const;

  cholmod_common common_;
  cholmod_factor* factor_ = nullptr;
  // The pattern the current factor_ was analysed for.
  int pattern_num_rows_ = -1;
  int pattern_num_cols_ = -1;
  std::vector<int> pattern_rows_;
  std::vector<int> pattern_cols_;
  int symbolic_factorizations_ = 0;
  int numeric_factorizations_ = 0;
};

}  // namespace internal
}  // namespace formwork
