// SPDX-License-Identifier: MIT
// CholmodNormalEquations::StartAnalysis: the symbolic analysis on a thread of its own gives the
// same factorization and solution as the analysis in the first Solve, is counted once, and a
// new pattern (or destruction) while it runs waits for it.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "cholmod_normal_equations.h"

namespace formwork {
namespace {

using internal::CholmodNormalEquations;

// A 2D grid Laplacian + I of `side` x `side` blocks of 3 columns, upper triangle, compressed
// columns with sorted rows (diagonal last); large enough (6,000 blocks) for METIS.
struct Grid {
  int n = 0;
  std::vector<int> column_starts{0}, rows, block_starts;
  std::vector<double> values;
  explicit Grid(int side) {
    const int blocks = side * side;
    n = 3 * blocks;
    for (int b = 0; b < blocks; ++b) {
      const int x = b % side, y = b / side;
      std::vector<int> neighbours;  // earlier blocks coupled to b
      if (y > 0) neighbours.push_back(b - side);
      if (x > 0) neighbours.push_back(b - 1);
      for (int q = 0; q < 3; ++q) {
        for (int a : neighbours) {
          for (int p = 0; p < 3; ++p) {
            rows.push_back(3 * a + p);
            values.push_back(p == q ? -1.0 : 0.0);
          }
        }
        for (int p = 0; p <= q; ++p) {
          rows.push_back(3 * b + p);
          values.push_back(p == q ? 5.0 : 0.1);
        }
        column_starts.push_back(static_cast<int>(rows.size()));
      }
      block_starts.push_back(3 * b);
    }
    block_starts.push_back(n);
  }
};

std::vector<double> SolveOnce(const Grid& grid, bool background, int* symbolic) {
  CholmodNormalEquations solver(1);
  solver.SetPattern(grid.n, grid.column_starts, grid.rows, grid.block_starts);
  if (background) solver.StartAnalysis();
  std::vector<double> rhs(static_cast<size_t>(grid.n)), x(rhs.size());
  for (int i = 0; i < grid.n; ++i) rhs[i] = std::cos(0.01 * i);
  const CholmodNormalEquations::Result result = solver.Solve(grid.values.data(), rhs.data(), x.data());
  EXPECT_TRUE(result.ok) << result.error;
  EXPECT_TRUE(result.factorized);
  *symbolic = solver.symbolic_factorizations();
  return x;
}

TEST(CholmodBackgroundAnalysis, SameSolutionAsTheAnalysisInTheFirstSolve) {
  const Grid grid(80);
  int symbolic_inline = 0, symbolic_background = 0;
  const std::vector<double> inline_x = SolveOnce(grid, false, &symbolic_inline);
  const std::vector<double> background_x = SolveOnce(grid, true, &symbolic_background);
  EXPECT_EQ(symbolic_inline, 1);
  EXPECT_EQ(symbolic_background, 1);
  ASSERT_EQ(inline_x.size(), background_x.size());
  for (size_t i = 0; i < inline_x.size(); ++i) ASSERT_EQ(inline_x[i], background_x[i]) << i;
}

TEST(CholmodBackgroundAnalysis, NewPatternOrDestructionWhileAnalysingWaits) {
  const Grid grid(80), small(50);
  {
    CholmodNormalEquations solver(1);
    solver.SetPattern(grid.n, grid.column_starts, grid.rows, grid.block_starts);
    solver.StartAnalysis();
  }  // destroyed while (or after) analysing
  CholmodNormalEquations solver(1);
  solver.SetPattern(grid.n, grid.column_starts, grid.rows, grid.block_starts);
  solver.StartAnalysis();
  solver.SetPattern(small.n, small.column_starts, small.rows, small.block_starts);
  std::vector<double> rhs(static_cast<size_t>(small.n), 1.0), x(rhs.size());
  const CholmodNormalEquations::Result result = solver.Solve(small.values.data(), rhs.data(), x.data());
  ASSERT_TRUE(result.ok) << result.error;
  // The first pattern's analysis was discarded with it; the second was analysed by Solve.
  EXPECT_EQ(solver.symbolic_factorizations(), 2);
  // Row 0 of the small grid: 5 x0 + 0.1 (x1 + x2) - x3 - x150 = 1 (its neighbours are blocks
  // 1 and 50).
  const double residual = 5.0 * x[0] + 0.1 * (x[1] + x[2]) - x[3] - x[150] - 1.0;
  EXPECT_LT(std::abs(residual), 1e-10);
}

}  // namespace
}  // namespace formwork
