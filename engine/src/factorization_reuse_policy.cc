// SPDX-License-Identifier: MIT
// The factorization-reuse decision (see factorization_reuse_policy.h) and the numbers behind it.
#include "factorization_reuse_policy.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formwork {
namespace internal {

double FactorizationsPerCgIteration(double factorization_flops, double factor_nonzeros,
                                    double matrix_nonzeros, int n) {
  // One CG iteration: the solve with L and L^T (2 flops per nonzero each), the product with the
  // symmetric J^T J from its upper triangle (4 per stored entry) and a dozen vector operations.
  // Those run at memory speed, the factorization at BLAS-3 speed, so one flop of CG takes
  // several times as long as one of the factorization. Measured with both in the same process
  // (a factorization of the first J^T J, then ten iterations of a preconditioner solve and a
  // product, one BLAS thread, three repetitions, load 4-5 from other work on the 2 cores),
  // factorization time over CG iteration time, against flops over CG flops:
  //   bunny00 drag (96,153 unknowns, 1.32 GFlop, nnz(L) 6.95 M):     6.7-7.2 against 39.8
  //   Loop bunny drag (384,591 unknowns, 11.0 GFlop, nnz(L) 35.6 M): 9.0-10.8 against 67
  //   fandisk bend (18,411 unknowns, 1.88 GFlop, nnz(L) 4.68 M):     13.5 against 89
  // i.e. a slowdown of 5.5-7.4; 6.5 fits all three within 15% (with two BLAS threads the
  // ratios were the same within the noise). The earlier model took 3 and so thought CG twice
  // as cheap as it is: on the Loop bunny it allowed 11 iterations per attempt where 5 already
  // cost half a factorization.
  constexpr double kCgSlowdown = 6.5;
  const double cg_flops = 4.0 * factor_nonzeros + 4.0 * matrix_nonzeros + 12.0 * n;
  if (!(factorization_flops > 0.0) || !(cg_flops > 0.0)) return 0.0;
  return factorization_flops / (kCgSlowdown * cg_flops);
}

double RelativeChange(const double* a, const double* b, long long size) {
  double change = 0.0, base = 0.0;
  for (long long k = 0; k < size; ++k) {
    const double d = a[k] - b[k];
    change += d * d;
    base += b[k] * b[k];
  }
  const double relative = std::sqrt(change / base);
  return std::isfinite(relative) ? relative : std::numeric_limits<double>::infinity();
}

FactorizationReusePolicy::FactorizationReusePolicy(int max_iterations)
    : max_iterations_(std::max(1, max_iterations)) {}

void FactorizationReusePolicy::Factorized(double cost_ratio) {
  have_factor_ = true;
  cost_ratio_ = cost_ratio;
  cycle_steps_ = 1;
  cycle_work_ = cost_ratio;
}

void FactorizationReusePolicy::Reset() {
  *this = FactorizationReusePolicy(max_iterations_);
}

int FactorizationReusePolicy::BeginStep(double relative_change) {
  if (!have_factor_ || !(cost_ratio_ >= kMinCostRatio)) return 0;
  // After k consecutive failures the next 2^(k-1) steps factorize directly (a safety net for
  // problems where the change test below misjudges).
  if (skip_steps_ > 0) {
    --skip_steps_;
    return 0;
  }
  // The relative change of J^T J since the factorization separates the attempts that converge
  // from those that fail. Measured at every attempt (tolerance 1e-3, the earlier policy, which
  // tried CG regardless of the change): bunny00's drag (30 steps) converged at changes 0.0024
  // to 0.0144 (2 to 6 iterations) and failed at 0.021 (6 iterations, 2.2e-3 left) and at 1.0
  // (the first steps); the Loop bunny's converged at 0.0026 to 0.016 (3 to 6 iterations) and
  // failed at 0.058, 1.0 and 1.5; fandisk's bend never converged (changes 0.029 to 1.0, 2 to 10
  // iterations each). The large changes are the first, large Gauss-Newton steps. Where CG
  // fails even below the limit (fandisk: at 0.0125, 0.0084, 0.0129 and 0.0094 with a budget of
  // 13), each failure halves the limit below the change it failed at.
  if (!(relative_change <= max_relative_change_)) return 0;
  // Each factorization starts a cycle: it, then steps solved by CG with its factor, each
  // dearer than the one before as J^T J drifts from the factorized matrix. The cycle's average
  // work per step falls while a step's CG costs less than that average, and rises after, so
  // CG may spend at most the average (in CG iterations, the factorization counted at
  // cost_ratio_); beyond, a new factorization, i.e. a new cycle, is cheaper (the renewal
  // argument for when to replace a part whose running cost grows). A cycle of steps that all
  // converge within their budgets so costs at most a factorization per step, and a failed
  // attempt at most the cycle's average (CG also gives up early once its convergence says it
  // cannot make the tolerance, CholmodNormalEquations::CannotConverge).
  const int budget = static_cast<int>(std::min<double>(max_iterations_, std::floor(cycle_average())));
  if (budget < kMinBudget) return 0;
  attempt_change_ = relative_change;
  return budget;
}

void FactorizationReusePolicy::Attempted(bool converged, int iterations) {
  if (converged) {
    failures_ = 0;
    ++cycle_steps_;
    cycle_work_ += iterations;
    return;
  }
  failures_ = std::min(failures_ + 1, 10);
  skip_steps_ = 1 << (failures_ - 1);
  max_relative_change_ = std::min(max_relative_change_, 0.5 * attempt_change_);
}

}  // namespace internal
}  // namespace formwork
