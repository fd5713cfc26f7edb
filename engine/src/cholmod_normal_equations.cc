// SPDX-License-Identifier: MIT
// CHOLMOD supernodal Cholesky of J^T J with the symbolic analysis reused across Gauss-Newton
// iterations (see cholmod_normal_equations.h).
#include "cholmod_normal_equations.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace formwork {
namespace internal {
namespace {

// Ceres' CRS rows of J (m x n) are exactly the compressed columns of J^T (n x m): CHOLMOD can
// read J^T in place, without a copy.
cholmod_sparse TransposedView(const ceres::CRSMatrix& jacobian) {
  cholmod_sparse a{};
  a.nrow = static_cast<size_t>(jacobian.num_cols);
  a.ncol = static_cast<size_t>(jacobian.num_rows);
  a.nzmax = jacobian.values.size();
  a.p = const_cast<int*>(jacobian.rows.data());
  a.i = const_cast<int*>(jacobian.cols.data());
  a.nz = nullptr;
  a.x = const_cast<double*>(jacobian.values.data());
  a.z = nullptr;
  a.stype = 0;
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  // Ceres does not promise sorted columns within a row; CHOLMOD accepts unsorted input.
  a.sorted = 0;
  a.packed = 1;
  return a;
}

}  // namespace

CholmodNormalEquations::CholmodNormalEquations() {
  cholmod_start(&common_);
  // Always supernodal: the BLAS-3 kernels are what make large mesh problems fast (with
  // OpenBLAS, DEPENDENCIES.md). Small problems lose nothing noticeable.
  common_.supernodal = CHOLMOD_SUPERNODAL;
  // A non-positive-definite J^T J is an expected, handled event (we regularize); keep CHOLMOD
  // from printing about it.
  common_.print = 0;
  common_.error_handler = nullptr;
}

CholmodNormalEquations::~CholmodNormalEquations() {
  if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
  cholmod_finish(&common_);
}

bool CholmodNormalEquations::SamePattern(const ceres::CRSMatrix& jacobian) const {
  return factor_ != nullptr && jacobian.num_rows == pattern_num_rows_ &&
         jacobian.num_cols == pattern_num_cols_ && jacobian.rows == pattern_rows_ &&
         jacobian.cols == pattern_cols_;
}

CholmodNormalEquations::Result CholmodNormalEquations::Solve(const ceres::CRSMatrix& jacobian,
                                                             const double* rhs,
                                                             double* solution) {
  auto start = std::chrono::steady_clock::now();
  Result result;
  const int n = jacobian.num_cols;
  cholmod_sparse jt = TransposedView(jacobian);

  // J^T J explicitly, upper triangle, symmetric (stype 1). Measured on the 10k-vertex grid of
  // bench/solver_bench.cc this is 10-20% faster per iteration than letting CHOLMOD factorize
  // the unsymmetric J^T as A A^T (which re-forms the products inside every factorization).
  cholmod_sparse* jtj = nullptr;
  {
    cholmod_sparse* full = cholmod_aat(&jt, nullptr, 0, 1, &common_);
    if (full != nullptr) {
      jtj = cholmod_copy(full, 1, 1, &common_);
      cholmod_free_sparse(&full, &common_);
    }
  }
  struct Free {
    cholmod_sparse** m;
    cholmod_common* c;
    ~Free() {
      if (*m != nullptr) cholmod_free_sparse(m, c);
    }
  } free_jtj{&jtj, &common_};
  if (jtj == nullptr) {
    result.error = "CHOLMOD could not form J^T J (status " + std::to_string(common_.status) + ")";
    return result;
  }
  result.assemble_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  start = std::chrono::steady_clock::now();

  if (!SamePattern(jacobian)) {
    if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
    factor_ = cholmod_analyze(jtj, &common_);
    if (factor_ == nullptr) {
      result.error = "CHOLMOD could not analyse J^T J (status " +
                     std::to_string(common_.status) + ")";
      return result;
    }
    ++symbolic_factorizations_;
    pattern_num_rows_ = jacobian.num_rows;
    pattern_num_cols_ = jacobian.num_cols;
    pattern_rows_ = jacobian.rows;
    pattern_cols_ = jacobian.cols;
  }

  // diag(J^T J) scales the regularization, so it is relative to the problem's own units.
  double max_diagonal = 0.0;
  {
    std::vector<double> diagonal(static_cast<size_t>(n), 0.0);
    for (size_t k = 0; k < jacobian.values.size(); ++k) {
      diagonal[static_cast<size_t>(jacobian.cols[k])] += jacobian.values[k] * jacobian.values[k];
    }
    for (double d : diagonal) max_diagonal = std::max(max_diagonal, d);
  }
  if (!(max_diagonal > 0.0) || !std::isfinite(max_diagonal)) max_diagonal = 1.0;

  // First the plain normal equations; only if they are not positive definite (or the solve is
  // not finite), progressively larger but still tiny shifts lambda I.
  const double relative_shifts[] = {0.0, 1e-12, 1e-10, 1e-8, 1e-6};
  cholmod_dense b{};
  b.nrow = static_cast<size_t>(n);
  b.ncol = 1;
  b.nzmax = static_cast<size_t>(n);
  b.d = static_cast<size_t>(n);
  b.x = const_cast<double*>(rhs);
  b.z = nullptr;
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  std::string last_error = "J^T J is not positive definite";
  for (double shift : relative_shifts) {
    const double lambda = shift * max_diagonal;
    double beta[2] = {lambda, 0.0};
    const int ok = cholmod_factorize_p(jtj, beta, nullptr, 0, factor_, &common_);
    ++numeric_factorizations_;
    if (!ok || common_.status == CHOLMOD_NOT_POSDEF || factor_->minor < factor_->n) {
      last_error = "J^T J + " + std::to_string(lambda) + " I is not positive definite (column " +
                   std::to_string(factor_->minor) + " of " + std::to_string(n) + ")";
      continue;
    }
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, factor_, &b, &common_);
    if (x == nullptr) {
      last_error = "CHOLMOD solve failed (status " + std::to_string(common_.status) + ")";
      continue;
    }
    const double* values = static_cast<const double*>(x->x);
    const bool finite = std::all_of(values, values + n, [](double v) { return std::isfinite(v); });
    if (finite) std::copy(values, values + n, solution);
    cholmod_free_dense(&x, &common_);
    if (!finite) {
      last_error = "the solution of the normal equations is not finite";
      continue;
    }
    result.ok = true;
    result.regularization = lambda;
    break;
  }
  if (!result.ok) result.error = last_error;
  result.factor_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace internal
}  // namespace formwork
