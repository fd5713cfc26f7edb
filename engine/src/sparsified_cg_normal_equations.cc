// SPDX-License-Identifier: MIT
// Preconditioned conjugate gradients on J^T J with the sparsified factor as preconditioner
// (see sparsified_cg_normal_equations.h).
#include "sparsified_cg_normal_equations.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "symmetric_upper_product.h"

namespace formwork {
namespace internal {
namespace {

double Dot(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}

}  // namespace

SparsifiedCgNormalEquations::SparsifiedCgNormalEquations(double tolerance, int max_iterations,
                                                         int num_threads)
    : tolerance_(tolerance), max_iterations_(max_iterations), preconditioner_(num_threads) {}

void SparsifiedCgNormalEquations::SetPattern(int n, const std::vector<int>& column_starts,
                                             const std::vector<int>& row_indices,
                                             const std::vector<int>& block_starts,
                                             const std::vector<std::pair<int, int>>& kept_pairs) {
  n_ = n;
  column_starts_ = column_starts;
  row_indices_ = row_indices;
  preconditioner_.SetPattern(n, column_starts, row_indices, block_starts, kept_pairs);
  for (auto* v : {&r_, &z_, &p_, &q_, &x_}) v->assign(static_cast<size_t>(n), 0.0);
}

void SparsifiedCgNormalEquations::Multiply(const double* values, const double* x, double* y) const {
  MultiplySymmetricUpper(n_, column_starts_, row_indices_, values, x, y);
}

SparsifiedCgNormalEquations::Result SparsifiedCgNormalEquations::Solve(const double* values,
                                                                       const double* rhs,
                                                                       double* solution) {
  const auto start = std::chrono::steady_clock::now();
  auto finish = [&](Result& result) {
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  Result result;
  std::copy(rhs, rhs + n_, r_.begin());
  const double rhs_norm = std::sqrt(Dot(r_, r_));
  if (!std::isfinite(rhs_norm)) {
    result.error = "the right-hand side is not finite";
    return finish(result);
  }
  if (rhs_norm == 0.0) {
    std::fill(solution, solution + n_, 0.0);
    result.converged = true;
    return finish(result);
  }
  const bool factorized = preconditioner_.Factorize(values, &result.error);
  result.preconditioner_seconds = preconditioner_.factorize_seconds();
  if (!factorized) return finish(result);
  std::fill(x_.begin(), x_.end(), 0.0);
  if (!preconditioner_.Apply(r_.data(), z_.data())) {
    result.error = "the preconditioner's solve failed";
    return finish(result);
  }
  p_ = z_;
  double rz = Dot(r_, z_);
  const double target = tolerance_ * rhs_norm;
  result.relative_residual = 1.0;
  for (int k = 1; k <= max_iterations_; ++k) {
    Multiply(values, p_.data(), q_.data());
    const double pq = Dot(p_, q_);
    if (!(pq > 0.0) || !(rz > 0.0) || !std::isfinite(pq)) {
      result.error = "conjugate gradients broke down (J^T J not positive definite)";
      return finish(result);
    }
    const double alpha = rz / pq;
    for (int i = 0; i < n_; ++i) {
      x_[i] += alpha * p_[i];
      r_[i] -= alpha * q_[i];
    }
    result.iterations = k;
    const double r_norm = std::sqrt(Dot(r_, r_));
    if (!std::isfinite(r_norm)) {
      result.error = "conjugate gradients produced a non-finite residual";
      return finish(result);
    }
    result.relative_residual = r_norm / rhs_norm;
    if (r_norm <= target) {
      std::copy(x_.begin(), x_.end(), solution);
      result.converged = true;
      return finish(result);
    }
    if (!preconditioner_.Apply(r_.data(), z_.data())) {
      result.error = "the preconditioner's solve failed";
      return finish(result);
    }
    const double rz_next = Dot(r_, z_);
    const double beta = rz_next / rz;
    rz = rz_next;
    for (int i = 0; i < n_; ++i) p_[i] = z_[i] + beta * p_[i];
  }
  result.error = "conjugate gradients did not reach the tolerance in " +
                 std::to_string(max_iterations_) + " iterations";
  return finish(result);
}

}  // namespace internal
}  // namespace formwork
