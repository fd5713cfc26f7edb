// SPDX-License-Identifier: MIT
// A cheap, positive definite preconditioner for Gauss-Newton matrices A = J^T J whose pattern is
// widened by a few wide-stencil energies: the Cholesky factor of a SPARSIFIED copy B of A.
// B keeps A's diagonal blocks and the off-diagonal blocks of a given set of block pairs (e.g.
// vertices that share a face: the pattern of the face energies), and moves every dropped
// off-diagonal block C_ij onto the diagonal as s w I in block (i, i) and s / w I in (j, j), with
// s = ||C_ij||_2 and w = sqrt(D_i / D_j) (D the mean diagonal entry of a block of A). Then
//   B - A = sum over dropped pairs of [[s w I, -C_ij], [-C_ij^T, s / w I]]
// and each term is positive semidefinite (a 2x2 block matrix [[a I, -C], [-C^T, b I]] is when
// a b >= ||C||_2^2), so B >= A > 0: B is positive definite, and the eigenvalues of B^-1 A lie in
// (0, 1]. The weight w shifts both blocks by the same fraction s / sqrt(D_i D_j) of their own
// diagonal: on bunny00's cross-scale processing CG took 75 iterations over the first 8 steps
// with it, 182 with w = 1. The principal-curvature energy couples the closed one-ring of each
// vertex, so its J^T J couples two rings; the one-ring pattern of B has far less fill (bunny00:
// nnz(L) 7.2 M against 24.3 M, 1.39 against 12.2 GFlop per factorization). Internal to the
// engine.
#pragma once

#include <ceres/problem.h>

#include <string>
#include <utility>
#include <vector>

#include "cholmod_normal_equations.h"
#include "solver_internal.h"

namespace formwork {
namespace internal {

/// The pairs (a, b), a < b, of free parameter blocks (indices into `free.blocks()`) that appear
/// together in a residual block of `problem` with at most `max_parameter_blocks` parameter
/// blocks (constant ones counted: they define the stencil). With 3, these are the pairs of
/// vertices that share a face in a problem of face energies. Sorted, without duplicates.
std::vector<std::pair<int, int>> NarrowStencilBlockPairs(const ceres::Problem& problem,
                                                         const FreeParameters& free,
                                                         int max_parameter_blocks = 3);

class SparsifiedPreconditioner {
 public:
  explicit SparsifiedPreconditioner(int num_threads = 2);

  /// A's pattern exactly as CholmodNormalEquations::SetPattern takes it (upper triangle of an
  /// n x n symmetric matrix, compressed columns, sorted rows including every diagonal entry),
  /// with `block_starts` the first column of each parameter block and n last (columns of one
  /// block share their pattern; empty: every column is its own block), and `kept_pairs` the
  /// block pairs (a < b) whose off-diagonal blocks B keeps. Builds B's pattern (analysed at the
  /// first Factorize, then reused for every later one).
  void SetPattern(int n, const std::vector<int>& column_starts, const std::vector<int>& row_indices,
                  const std::vector<int>& block_starts,
                  const std::vector<std::pair<int, int>>& kept_pairs);

  /// Forms B from A's `values` (on SetPattern's pattern) and factorizes it. False, with the
  /// reason in `error`, if B (after the tiny diagonal shifts CholmodNormalEquations tries) is
  /// not positive definite, which needs a singular A.
  bool Factorize(const double* values, std::string* error);
  /// z = B^-1 r with the last factorization (n entries each, not aliased). False if there is no
  /// factorization or the result is not finite.
  bool Apply(const double* r, double* z) { return factor_.SolveFactorized(r, z); }

  /// B's pattern (upper triangle, as SetPattern's) and the values of the last Factorize.
  const std::vector<int>& column_starts() const { return column_starts_; }
  const std::vector<int>& row_indices() const { return row_indices_; }
  const std::vector<double>& values() const { return values_; }
  /// Entries of A's upper triangle that B drops (moved onto the diagonal).
  size_t num_dropped_entries() const { return dropped_.size(); }
  /// Wall seconds of the last Factorize (forming B, analysis if any, factorization).
  double factorize_seconds() const { return factorize_seconds_; }

 private:
  struct DroppedEntry {
    int source;  // index into A's values
    int pair;    // dropped block pair
    int offset;  // into the pair's row-major block within scratch_
  };
  struct DroppedPair {
    int row_block, column_block;
    int rows, columns;
    int offset;  // into scratch_
  };

  CholmodNormalEquations factor_;
  int n_ = 0;
  std::vector<int> column_starts_;
  std::vector<int> row_indices_;
  std::vector<int> source_;     // for each entry of B, its index in A's values
  std::vector<int> diagonal_;   // for each column, the index of its diagonal entry in B
  std::vector<int> block_starts_;
  std::vector<DroppedEntry> dropped_;
  std::vector<DroppedPair> pairs_;
  std::vector<double> scratch_;  // the dropped blocks, densely
  std::vector<double> values_;
  std::vector<double> block_diagonal_;  // mean diagonal entry of each block of A
  std::vector<double> zero_;     // a right-hand side for the factorizing solve
  std::vector<double> ignored_;
  double factorize_seconds_ = 0.0;
};

}  // namespace internal
}  // namespace formwork
