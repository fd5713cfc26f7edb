// SPDX-License-Identifier: MIT
// When a Gauss-Newton step is solved by CG preconditioned with the last factorization instead
// of a new one (engine/src/factorization_reuse_policy.h): the decision itself, its cost model
// against the measurements it was calibrated on, and CholmodNormalEquations following it on
// a dense SPD matrix (expensive to factorize) and a tridiagonal one (cheap).
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "cholmod_normal_equations.h"
#include "factorization_reuse_policy.h"

namespace formwork {
namespace {

using internal::CholmodNormalEquations;
using internal::FactorizationReusePolicy;
using internal::FactorizationsPerCgIteration;
using internal::RelativeChange;

TEST(FactorizationReusePolicy, NeverTriesCgBeforeAFactorization) {
  FactorizationReusePolicy policy(20);
  EXPECT_EQ(policy.BeginStep(0.0), 0);
}

TEST(FactorizationReusePolicy, CgAtAQuarterOfAFactorizationIsNeverTried) {
  FactorizationReusePolicy policy(20);
  for (int step = 0; step < 10; ++step) {
    policy.Factorized(4.0);  // one CG iteration costs a quarter of a factorization
    EXPECT_EQ(policy.BeginStep(0.0), 0) << "step " << step;
  }
}

TEST(FactorizationReusePolicy, CgAtAFiftiethOfAFactorizationIsTriedWithinMaxIterations) {
  FactorizationReusePolicy policy(20);
  policy.Factorized(50.0);
  EXPECT_EQ(policy.BeginStep(1e-3), 20);  // the cycle's average (50) capped by max_iterations
  FactorizationReusePolicy generous(100);
  generous.Factorized(50.0);
  EXPECT_EQ(generous.BeginStep(1e-3), 50);
}

TEST(FactorizationReusePolicy, LargeChangesOfTheMatrixFactorize) {
  FactorizationReusePolicy policy(20);
  policy.Factorized(50.0);
  EXPECT_EQ(policy.BeginStep(1.0), 0);
  EXPECT_EQ(policy.BeginStep(1.01 * FactorizationReusePolicy::kMaxRelativeChange), 0);
  EXPECT_EQ(policy.BeginStep(std::numeric_limits<double>::infinity()), 0);
  EXPECT_EQ(policy.BeginStep(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(policy.BeginStep(0.99 * FactorizationReusePolicy::kMaxRelativeChange), 20);
}

TEST(FactorizationReusePolicy, BudgetIsTheCycleAverageWorkPerStep) {
  FactorizationReusePolicy policy(20);
  policy.Factorized(10.0);
  EXPECT_EQ(policy.BeginStep(1e-3), 10);
  policy.Attempted(true, 4);               // (10 + 4) / 2 = 7
  EXPECT_DOUBLE_EQ(policy.cycle_average(), 7.0);
  EXPECT_EQ(policy.BeginStep(1e-3), 7);
  policy.Attempted(true, 6);               // 20 / 3
  EXPECT_EQ(policy.BeginStep(1e-3), 6);
  policy.Attempted(true, 2);               // 22 / 4
  EXPECT_EQ(policy.BeginStep(1e-3), 5);
  // A cycle that has become as cheap as CG's minimum stops trying: 6 steps of 1 iteration.
  FactorizationReusePolicy cheap(20);
  cheap.Factorized(5.0);
  for (int k = 0; k < 3; ++k) {
    ASSERT_GE(cheap.BeginStep(1e-3), FactorizationReusePolicy::kMinBudget);
    cheap.Attempted(true, 1);
  }
  EXPECT_EQ(cheap.BeginStep(1e-3), 2);     // 8 / 4
  cheap.Attempted(true, 1);                // 9 / 5
  EXPECT_EQ(cheap.BeginStep(1e-3), 0);
  // A new factorization starts a new cycle.
  cheap.Factorized(5.0);
  EXPECT_EQ(cheap.BeginStep(1e-3), 5);
}

TEST(FactorizationReusePolicy, FailuresBackOffAndTightenTheChangeLimit) {
  FactorizationReusePolicy policy(20);
  policy.Factorized(50.0);
  ASSERT_EQ(policy.BeginStep(0.012), 20);
  policy.Attempted(false, 20);
  policy.Factorized(50.0);                 // the failed step is factorized
  EXPECT_DOUBLE_EQ(policy.max_relative_change(), 0.006);
  EXPECT_EQ(policy.BeginStep(1e-4), 0);    // one step skipped after one failure
  EXPECT_EQ(policy.BeginStep(0.007), 0);   // above the new limit
  ASSERT_EQ(policy.BeginStep(0.005), 20);
  policy.Attempted(false, 3);              // second failure in a row: two steps skipped
  policy.Factorized(50.0);
  EXPECT_DOUBLE_EQ(policy.max_relative_change(), 0.0025);
  EXPECT_EQ(policy.BeginStep(1e-4), 0);
  EXPECT_EQ(policy.BeginStep(1e-4), 0);
  ASSERT_EQ(policy.BeginStep(1e-4), 20);
  policy.Attempted(true, 3);               // a success resets the back-off, not the limit
  EXPECT_GT(policy.BeginStep(1e-4), 0);
  EXPECT_DOUBLE_EQ(policy.max_relative_change(), 0.0025);
  policy.Reset();
  EXPECT_EQ(policy.BeginStep(1e-4), 0);
  policy.Factorized(50.0);
  EXPECT_DOUBLE_EQ(policy.max_relative_change(), FactorizationReusePolicy::kMaxRelativeChange);
}

// The cost model against the ratios measured on the benchmark's problems (the .cc lists them):
// a factorization over one CG iteration, 6.7-7.2 on bunny00's drag, 9.0-10.8 on the Loop
// bunny's, 13.5 on the fandisk bend; the model must be within 20% of each.
TEST(FactorizationsPerCgIteration, MatchesTheMeasuredRatios) {
  struct Case { const char* name; double flops, lnz, nnz; int n; double low, high; };
  const Case cases[] = {
      {"bunny00 drag", 1.32e9, 6950280, 1053462, 96153, 6.7, 7.2},
      {"Loop bunny drag", 1.10e10, 35628405, 4222149, 384591, 9.0, 10.8},
      {"fandisk bend", 1.88e9, 4684035, 559965, 18411, 13.5, 13.5},
  };
  for (const Case& c : cases) {
    const double ratio = FactorizationsPerCgIteration(c.flops, c.lnz, c.nnz, c.n);
    std::printf("%s: model %.2f, measured %.1f-%.1f\n", c.name, ratio, c.low, c.high);
    EXPECT_GT(ratio, 0.8 * c.low) << c.name;
    EXPECT_LT(ratio, 1.2 * c.high) << c.name;
  }
  EXPECT_EQ(FactorizationsPerCgIteration(0.0, 10.0, 10.0, 3), 0.0);
  EXPECT_EQ(FactorizationsPerCgIteration(1e6, 0.0, 0.0, 0), 0.0);
}

TEST(RelativeChange, IsTheFrobeniusChangeOverTheReference) {
  const std::vector<double> a = {3.0, 4.0, 1.0}, b = {3.0, 0.0, 1.0};
  EXPECT_DOUBLE_EQ(RelativeChange(a.data(), b.data(), 3), 4.0 / std::sqrt(10.0));
  EXPECT_EQ(RelativeChange(b.data(), b.data(), 3), 0.0);
  const std::vector<double> zero = {0.0, 0.0, 0.0};
  EXPECT_TRUE(std::isinf(RelativeChange(a.data(), zero.data(), 3)));
  const std::vector<double> nan = {std::nan(""), 0.0, 0.0};
  EXPECT_TRUE(std::isinf(RelativeChange(nan.data(), b.data(), 3)));
}

// A symmetric positive definite matrix in CholmodNormalEquations' layout (upper triangle,
// compressed columns, sorted rows, diagonal last), blocks of 3 columns.
struct UpperMatrix {
  int n = 0;
  std::vector<int> column_starts, rows, block_starts;
  std::vector<double> values;
};

// Dense: B^T B / n + I with B random, factorization ~n^3/3 flops against ~n^2 per CG iteration.
UpperMatrix DenseSpd(int n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> b(static_cast<size_t>(n) * n);
  for (double& v : b) v = uniform(random);
  UpperMatrix m;
  m.n = n;
  m.column_starts.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      double sum = 0.0;
      for (int k = 0; k < n; ++k) sum += b[k * n + i] * b[k * n + j];
      m.rows.push_back(i);
      m.values.push_back(sum / n + (i == j ? 1.0 : 0.0));
    }
    m.column_starts.push_back(static_cast<int>(m.rows.size()));
  }
  for (int c = 0; c <= n; c += 3) m.block_starts.push_back(c);
  if (m.block_starts.back() != n) m.block_starts.push_back(n);
  return m;
}

// Tridiagonal 1D Laplacian + I: its factorization costs a few flops per column.
UpperMatrix Tridiagonal(int n) {
  UpperMatrix m;
  m.n = n;
  m.column_starts.push_back(0);
  for (int j = 0; j < n; ++j) {
    if (j > 0) {
      m.rows.push_back(j - 1);
      m.values.push_back(-1.0);
    }
    m.rows.push_back(j);
    m.values.push_back(3.0);
    m.column_starts.push_back(static_cast<int>(m.rows.size()));
  }
  for (int c = 0; c <= n; c += 3) m.block_starts.push_back(c);
  if (m.block_starts.back() != n) m.block_starts.push_back(n);
  return m;
}

// |A x - rhs| / |rhs| for the symmetric A stored as its upper triangle.
double RelativeResidual(const UpperMatrix& m, const std::vector<double>& values,
                        const std::vector<double>& x, const std::vector<double>& rhs) {
  std::vector<double> y(static_cast<size_t>(m.n), 0.0);
  for (int j = 0; j < m.n; ++j) {
    for (int k = m.column_starts[j]; k < m.column_starts[j + 1]; ++k) {
      const int i = m.rows[k];
      y[i] += values[k] * x[j];
      if (i != j) y[j] += values[k] * x[i];
    }
  }
  double r = 0.0, b = 0.0;
  for (int i = 0; i < m.n; ++i) {
    r += (y[i] - rhs[i]) * (y[i] - rhs[i]);
    b += rhs[i] * rhs[i];
  }
  return std::sqrt(r / b);
}

CholmodNormalEquations::Reuse SmallProblemReuse() {
  CholmodNormalEquations::Reuse reuse;
  reuse.enabled = true;
  reuse.min_blocks = 1;  // these matrices are small; the decision is what is tested
  return reuse;
}

TEST(CholmodNormalEquationsReuse, ExpensiveFactorizationIsReusedWhileTheMatrixChangesLittle) {
  const UpperMatrix m = DenseSpd(600, 7);
  CholmodNormalEquations solver(1);
  solver.SetReuse(SmallProblemReuse());
  solver.SetPattern(m.n, m.column_starts, m.rows, m.block_starts);
  std::vector<double> rhs(static_cast<size_t>(m.n)), x(rhs.size());
  for (int i = 0; i < m.n; ++i) rhs[i] = std::sin(0.1 * i);

  const CholmodNormalEquations::Result first = solver.Solve(m.values.data(), rhs.data(), x.data());
  ASSERT_TRUE(first.ok) << first.error;
  EXPECT_TRUE(first.factorized);
  EXPECT_LT(RelativeResidual(m, m.values, x, rhs), 1e-10);

  // 0.1% away from the factorized matrix: CG with the old factor, no factorization.
  std::vector<double> near = m.values;
  for (size_t k = 0; k < near.size(); ++k) near[k] *= 1.0 + 1e-3 * std::cos(0.7 * k);
  const double change = RelativeChange(near.data(), m.values.data(), static_cast<long long>(near.size()));
  ASSERT_LT(change, FactorizationReusePolicy::kMaxRelativeChange);
  const CholmodNormalEquations::Result second = solver.Solve(near.data(), rhs.data(), x.data());
  ASSERT_TRUE(second.ok) << second.error;
  std::printf("change %.3g: factorized %d, CG iterations %d, residual %.3g\n", change,
              second.factorized, second.cg_iterations, RelativeResidual(m, near, x, rhs));
  EXPECT_FALSE(second.factorized);
  EXPECT_GT(second.cg_iterations, 0);
  EXPECT_LE(RelativeResidual(m, near, x, rhs), 1e-3 * (1 + 1e-9));
  EXPECT_EQ(solver.numeric_factorizations(), 1);

  // 30% away (scaled, so still positive definite): factorized directly, without a CG attempt.
  std::vector<double> far = m.values;
  for (double& v : far) v *= 1.3;
  const CholmodNormalEquations::Result third = solver.Solve(far.data(), rhs.data(), x.data());
  ASSERT_TRUE(third.ok) << third.error;
  EXPECT_TRUE(third.factorized);
  EXPECT_EQ(third.cg_iterations, 0);
  EXPECT_LT(RelativeResidual(m, far, x, rhs), 1e-10);
  EXPECT_EQ(solver.numeric_factorizations(), 2);
}

TEST(CholmodNormalEquationsReuse, CheapFactorizationIsNeverReused) {
  const UpperMatrix m = Tridiagonal(3000);
  CholmodNormalEquations solver(1);
  solver.SetReuse(SmallProblemReuse());
  solver.SetPattern(m.n, m.column_starts, m.rows, m.block_starts);
  std::vector<double> rhs(static_cast<size_t>(m.n), 1.0), x(rhs.size());
  std::vector<double> values = m.values;
  for (int step = 0; step < 5; ++step) {
    values[0] = 3.0 + 1e-6 * step;  // a tiny change each step
    const CholmodNormalEquations::Result result = solver.Solve(values.data(), rhs.data(), x.data());
    ASSERT_TRUE(result.ok) << result.error;
    EXPECT_TRUE(result.factorized) << "step " << step;
    EXPECT_EQ(result.cg_iterations, 0) << "step " << step;
  }
  EXPECT_EQ(solver.numeric_factorizations(), 5);
}

}  // namespace
}  // namespace formwork
