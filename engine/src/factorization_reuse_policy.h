// SPDX-License-Identifier: MIT
// When a Gauss-Newton step's normal equations are solved by conjugate gradients preconditioned
// with an earlier step's Cholesky factor instead of a new factorization, and with how many CG
// iterations at most (CholmodNormalEquations::Solve, SolverOptions::reuse_factorization).
// The decision uses only counts from the factor's structure and the matrix values, never the
// clock, so the same input always gives the same iterates whatever the machine's load.
// Internal to the engine.
#pragma once

namespace formwork {
namespace internal {

/// How many CG iterations (one solve with the factor, i.e. two triangular solves, and one
/// product with J^T J) cost as much as one numeric factorization, estimated from CHOLMOD's
/// flop count `factorization_flops` of the factorization, the factor's `factor_nonzeros`
/// (nnz(L)), the stored upper triangle's `matrix_nonzeros` and the order `n`. Calibrated on
/// this project's meshes (see the .cc): bunny00's drag about 6, the 150k-vertex Loop bunny
/// about 10, fandisk about 14. 0 if the counts are not positive.
double FactorizationsPerCgIteration(double factorization_flops, double factor_nonzeros,
                                    double matrix_nonzeros, int n);

/// The relative change ||A - B||_F / ||B||_F of the stored entries of two matrices on the same
/// pattern (`size` values each); +infinity if B is zero or anything is not finite.
double RelativeChange(const double* a, const double* b, long long size);

class FactorizationReusePolicy {
 public:
  /// Never more CG iterations per step than the caller's `max_iterations` (>= 1).
  explicit FactorizationReusePolicy(int max_iterations);

  /// A factorization is reused only if it costs at least this many CG iterations: CG with
  /// the last factor has never converged in fewer than 2 on this project's problems, mostly in
  /// 3 to 6, so a cheaper factorization saves little and a failed attempt costs most of one.
  static constexpr double kMinCostRatio = 5.0;
  /// Within a cycle, no attempt with fewer iterations than this (CG never converged in one).
  static constexpr int kMinBudget = 2;
  /// CG is tried only while J^T J is within this relative (Frobenius) change of the factorized
  /// one: beyond it the old factor is too far from the matrix for CG to converge in a few
  /// iterations (see the .cc for the measurements). After a failed attempt at change c the
  /// limit drops to c / 2 for the rest of the solve.
  static constexpr double kMaxRelativeChange = 0.02;

  /// A numeric factorization was just done (this step, or the first): a new cycle starts in
  /// which the factor preconditions the next steps. `cost_ratio` is
  /// FactorizationsPerCgIteration for it.
  void Factorized(double cost_ratio);

  /// Called once per step before it is solved, with the relative change of this step's J^T J
  /// from the factorized one (RelativeChange). Returns the CG iteration budget for this step,
  /// or 0 when the step should be factorized directly: no factorization yet, CG backing off
  /// after failures, the matrix changed too much, or CG not expected to beat the cycle's
  /// average cost per step (see the .cc for the rule).
  int BeginStep(double relative_change);

  /// The outcome of the CG attempt BeginStep allowed: `converged` after `iterations`. A
  /// failure is followed by a factorization of the same step (the caller calls Factorized).
  void Attempted(bool converged, int iterations);

  /// Forgets the factorization and the history (new pattern): BeginStep returns 0 until
  /// Factorized.
  void Reset();

  /// The change limit now in force, and the cycle's average work per step in CG iterations
  /// (the budget before the caps), for diagnostics.
  double max_relative_change() const { return max_relative_change_; }
  double cycle_average() const { return cycle_steps_ > 0 ? cycle_work_ / cycle_steps_ : 0.0; }

 private:
  int max_iterations_;
  bool have_factor_ = false;
  double cost_ratio_ = 0.0;    // of the current factor, in CG iterations
  int cycle_steps_ = 0;        // steps solved since the factorization, by it or by CG
  double cycle_work_ = 0.0;    // their work in CG iterations, the factorization's included
  int failures_ = 0;           // consecutive failed attempts
  int skip_steps_ = 0;         // steps left that factorize without trying CG
  double max_relative_change_ = kMaxRelativeChange;
  double attempt_change_ = 0.0;  // the relative change at the current attempt
};

}  // namespace internal
}  // namespace formwork
