// SPDX-License-Identifier: MIT
// Solves the Gauss-Newton normal equations (J^T J) d = b with CHOLMOD's supernodal Cholesky.
// The caller assembles J^T J itself, on a sparsity pattern fixed for the whole solve
// (residual_evaluator.h), so the symbolic analysis (fill-reducing ordering and supernode
// structure) is done once, as DEPENDENCIES.md and thesis 2.2.3 item 4 advise: every later
// Gauss-Newton iteration pays only for the numeric factorization and the solves.
// Internal to the engine (CHOLMOD is a private dependency).
#pragma once

#include <string>
#include <thread>
#include <vector>

#include <cholmod.h>

namespace formwork {
namespace internal {

class CholmodNormalEquations {
 public:
  /// `num_threads` is what the BLAS under CHOLMOD may use during factorizations (OpenBLAS) of
  /// at least kMinFlopsForBlasThreads; smaller ones use one.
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

  /// Starts the symbolic analysis of SetPattern's pattern (the fill-reducing ordering, 1 s of
  /// METIS on the 150k-vertex Loop bunny) on a thread of its own, so that it overlaps with
  /// what the caller does before the first Solve, which waits for it (without this call the
  /// first Solve analyses). Until then only Solve, SolveFactorized, SetPattern and the
  /// destructor may be called, and each of them waits for the analysis first.
  void StartAnalysis();

  /// Reuse of the last factorization across Gauss-Newton steps (see Solve). Off by default.
  struct Reuse {
    bool enabled = false;
    /// Only problems with at least this many non-empty parameter blocks reuse: below, one
    /// factorization is cheap and the plain direct solve is kept.
    int min_blocks = 2000;
    /// Conjugate gradients stop when |A d - rhs| <= tolerance |rhs|.
    double tolerance = 1e-3;
    /// CG iterations before giving up and factorizing A (CG also gives up once its estimated
    /// work reaches half a factorization's).
    int max_iterations = 20;
  };
  void SetReuse(const Reuse& reuse) { reuse_ = reuse; }

  struct Result {
    bool ok = false;
    std::string error;              ///< why it failed, when !ok
    double regularization = 0.0;    ///< lambda of (J^T J + lambda I) actually factorized
    double factor_seconds = 0.0;    ///< analysis (if any) + factorization + solves (+ CG)
    bool factorized = false;        ///< a numeric factorization of these values was done
    int cg_iterations = 0;          ///< conjugate-gradient iterations (reuse), 0 if direct
    double relative_residual = 0.0;  ///< |A d - rhs| / |rhs| when CG solved it
  };

  /// Solves (J^T J + lambda I) d = rhs for d, with `values` the entries of J^T J on the
  /// pattern of SetPattern, lambda = 0 unless the factorization fails (J rank deficient); then
  /// lambda grows from 1e-12 to 1e-6 times max diag(J^T J). `rhs` and `solution` have n
  /// entries. Returns a Result with ok = false if no lambda gives a finite solution.
  ///
  /// With reuse enabled (SetReuse) and a factorization of an earlier matrix at hand, it first
  /// solves J^T J d = rhs by conjugate gradients preconditioned with that factorization (the
  /// Gauss-Newton matrix changes little from one step to the next, so CG converges in a few
  /// iterations, each two triangular solves and one product with J^T J instead of a numeric
  /// factorization). It factorizes the new matrix, as without reuse, when CG does not reach
  /// the tolerance within max_iterations or half a factorization's estimated work (or its
  /// mean contraction so far says it will not, 10x short), breaks down, or when the CG work since the last factorization reaches one factorization's (a
  /// fresh preconditioner is then cheaper than slow CG). After k consecutive failed CG
  /// attempts the next 2^(k-1) steps factorize directly. The work is estimated from flop counts, not timed, so the choice,
  /// and the iterates, do not depend on the machine's load.
  Result Solve(const double* values, const double* rhs, double* solution);

  /// Solves with the factorization the last successful Solve computed (of its J^T J + lambda I)
  /// for another right-hand side: two triangular solves, no factorization (used when that
  /// matrix is a preconditioner). `rhs` and `solution` have n entries and may not alias. False,
  /// `solution` unspecified, if there is no such factorization or the result is not finite.
  bool SolveFactorized(const double* rhs, double* solution);

  int symbolic_factorizations() const { return symbolic_factorizations_; }
  int numeric_factorizations() const { return numeric_factorizations_; }

 private:
  /// Below this many parameter blocks CHOLMOD's default ordering (AMD) is used.
  static constexpr int kMinBlocksForMetis = 2000;
  /// Up to this many unknowns AMD is analysed first, and kept (METIS not run) when its
  /// factorization would take fewer than kMinFlopsForMetis flops: about 0.1 s here, where the
  /// flops METIS saves are worth less than its analysis. Larger problems always use METIS.
  static constexpr int kMaxColumnsForAmdProbe = 50000;
  static constexpr double kMinFlopsForMetis = 5e8;

  /// Factorizations estimated below this many flops run the BLAS on one thread.
  static constexpr double kMinFlopsForBlasThreads = 1e9;

  cholmod_factor* Analyze(cholmod_sparse* jtj);
  // The analysis of the pattern into factor_ (analysis_ok_, analysis_seconds_), on whichever
  // thread runs it; FinishAnalysis waits for a StartAnalysis thread and counts the result.
  void AnalyzePattern();
  void FinishAnalysis();
  // The BLAS threads for this factorization's size (factorization_flops_ must be set).
  int BlasThreads() const;
  // Preconditioned CG on the caller's values; false if it did not converge.
  bool SolveByReuse(const double* values, const double* rhs, double* solution,
                    int max_iterations, Result* result);
  // True when CG, after `iterations` of at most `max_iterations`, with the residual at
  // `relative_residual` times the right-hand side's, is not expected to reach the tolerance
  // within its budget (see the .cc for the rule and the numbers behind it).
  bool CannotConverge(int iterations, double relative_residual, int max_iterations) const;
  // y = A x for the symmetric A stored as the upper triangle on our pattern.
  void Multiply(const double* values, const double* x, double* y) const;

  cholmod_common common_;
  cholmod_factor* factor_ = nullptr;
  int n_ = 0;
  std::vector<int> column_starts_;
  std::vector<int> row_indices_;
  std::vector<int> block_starts_;
  int num_threads_ = 1;
  int symbolic_factorizations_ = 0;
  std::thread analysis_;            // a StartAnalysis in progress
  bool analysis_pending_ = false;   // factor_ analysed but not yet counted and reported
  bool analysis_ok_ = false;
  double analysis_seconds_ = 0.0;
  int numeric_factorizations_ = 0;

  Reuse reuse_;
  bool have_factor_ = false;           // factor_ holds a valid numeric factorization
  double factorization_seconds_ = 0.0;  // what the last one took
  int cg_iterations_ = 0;               // CG iterations since then
  double factorization_flops_ = 0.0;    // of one numeric factorization (CHOLMOD's estimate)
  double lnz_ = 0.0;                    // nnz(L)
  int failures_ = 0;                    // consecutive CG failures
  int skip_steps_ = 0;                  // steps left that factorize without trying CG
  // Reused CHOLMOD workspaces of the preconditioner solves (cholmod_solve2).
  cholmod_dense* solve_x_ = nullptr;
  cholmod_dense* solve_y_ = nullptr;
  cholmod_dense* solve_e_ = nullptr;
};

}  // namespace internal
}  // namespace formwork
