// SPDX-License-Identifier: MIT
// CHOLMOD supernodal Cholesky of a caller-assembled J^T J, with the symbolic analysis done once
// per pattern (see cholmod_normal_equations.h).
#include "cholmod_normal_equations.h"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace formwork {
namespace internal {
namespace {

// How many threads the BLAS under CHOLMOD uses. Debian's CHOLMOD calls whatever libblas.so.3
// the alternatives system selects; with libopenblas0-pthread that is OpenBLAS, which by default
// starts one thread per core and keeps them spinning after each call, so they compete with the
// evaluator's own threads. Looked up at run time: with another BLAS (ATLAS, the reference BLAS)
// the symbol is absent and nothing is changed. FORMWORK_BLAS_THREADS overrides (benchmarks).
void SetBlasThreads(int num_threads) {
  using SetThreads = void (*)(int);
  static const SetThreads set_threads =
      reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set_threads == nullptr) return;
  if (const char* forced = std::getenv("FORMWORK_BLAS_THREADS")) {
    const int value = std::atoi(forced);
    if (value > 0) num_threads = value;
  }
  set_threads(std::max(1, num_threads));
}

}  // namespace

CholmodNormalEquations::CholmodNormalEquations(int num_threads) : num_threads_(num_threads) {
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

void CholmodNormalEquations::SetPattern(int n, const std::vector<int>& column_starts,
                                        const std::vector<int>& row_indices) {
  if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
  n_ = n;
  column_starts_ = column_starts;
  row_indices_ = row_indices;
}

CholmodNormalEquations::Result CholmodNormalEquations::Solve(const double* values,
                                                             const double* rhs,
                                                             double* solution) {
  const auto start = std::chrono::steady_clock::now();
  Result result;
  const int n = n_;
  // A view of the caller's values on our pattern: upper triangle, symmetric (stype 1).
  cholmod_sparse jtj{};
  jtj.nrow = static_cast<size_t>(n);
  jtj.ncol = static_cast<size_t>(n);
  jtj.nzmax = row_indices_.size();
  jtj.p = column_starts_.data();
  jtj.i = row_indices_.data();
  jtj.nz = nullptr;
  jtj.x = const_cast<double*>(values);
  jtj.z = nullptr;
  jtj.stype = 1;
  jtj.itype = CHOLMOD_INT;
  jtj.xtype = CHOLMOD_REAL;
  jtj.dtype = CHOLMOD_DOUBLE;
  jtj.sorted = 1;
  jtj.packed = 1;

  SetBlasThreads(num_threads_);
  if (factor_ == nullptr) {
    if (const char* ordering = std::getenv("FORMWORK_CHOLMOD_ORDERING")) {
      const std::string name = ordering;
      common_.nmethods = 1;
      common_.method[0].ordering = name == "metis"    ? CHOLMOD_METIS
                                   : name == "nesdis" ? CHOLMOD_NESDIS
                                   : name == "amd"    ? CHOLMOD_AMD
                                                      : CHOLMOD_AMD;
      if (name == "all") common_.nmethods = 9;
      if (name == "default") common_.nmethods = 0;
    }
    factor_ = cholmod_analyze(&jtj, &common_);
    if (factor_ == nullptr) {
      result.error = "CHOLMOD could not analyse J^T J (status " +
                     std::to_string(common_.status) + ")";
      return result;
    }
    ++symbolic_factorizations_;
    if (std::getenv("FORMWORK_CHOLMOD_STATS")) {
      std::fprintf(stderr, "cholmod: n %d nnz(upper) %zu lnz %.0f flops %.3g ordering %d super %d\n", n,
                   row_indices_.size(), common_.lnz, common_.fl, factor_->ordering, factor_->is_super);
    }
  }

  // diag(J^T J) scales the regularization, so it is relative to the problem's own units. The
  // diagonal is the last entry of each sorted upper column.
  double max_diagonal = 0.0;
  for (int c = 0; c < n; ++c) {
    if (column_starts_[c + 1] > column_starts_[c]) {
      max_diagonal = std::max(max_diagonal, values[column_starts_[c + 1] - 1]);
    }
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
    const int ok = cholmod_factorize_p(&jtj, beta, nullptr, 0, factor_, &common_);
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
    const double* values_x = static_cast<const double*>(x->x);
    const bool finite =
        std::all_of(values_x, values_x + n, [](double v) { return std::isfinite(v); });
    if (finite) std::copy(values_x, values_x + n, solution);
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
