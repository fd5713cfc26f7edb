// SPDX-License-Identifier: MIT
// formwork::Solve where things go wrong: trial points that a cost function refuses (returns
// false) or where the energy is NaN must be rejected by the line search and never returned;
// an invalid initial point fails cleanly; a rank-deficient J^T J is regularized (and says so);
// the callback cancels, leaving a valid iterate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "formwork/solver.h"
#include "test_problems.h"

namespace {

using formwork::SolverOptions;
using formwork::SolverSummary;
using Minimizer = formwork::SolverOptions::Minimizer;
using namespace formwork_test;

std::string Name(const ::testing::TestParamInfo<Minimizer>& info) {
  return info.param == Minimizer::kGaussNewton ? "GaussNewton" : "LevenbergMarquardt";
}

class RefusedRegion
    : public ::testing::TestWithParam<std::tuple<Minimizer, OneSided::Mode>> {};

// F = (x - 5)^2 exists only for x <= 2. Every full Gauss-Newton step lands at x = 5, in the
// refused region; the line search must halve back into x <= 2 every time, so the solve creeps
// up to the boundary x = 2 and stops there with a finite, valid state.
TEST_P(RefusedRegion, TrialPointsBeyondTheLimitAreRejected) {
  const auto [minimizer, mode] = GetParam();
  double x = 0.0;
  ceres::Problem problem;
  problem.AddResidualBlock(new OneSided(5.0, 2.0, mode), nullptr, &x);
  SolverOptions options;
  options.minimizer = minimizer;
  options.max_iterations = 200;
  const SolverSummary summary = formwork::Solve(problem, options);
  std::printf("%s mode=%d: termination=%s iterations=%d x=%.15g F=%.15g\n",
              summary.minimizer.c_str(), static_cast<int>(mode), summary.termination.c_str(),
              summary.iterations, x, summary.final_cost);
  ASSERT_TRUE(std::isfinite(x));
  EXPECT_LE(x, 2.0);
  EXPECT_GT(x, 1.99);
  EXPECT_TRUE(summary.converged) << summary.termination;
  EXPECT_TRUE(std::isfinite(summary.final_cost));
  EXPECT_NEAR(summary.final_cost, (x - 5.0) * (x - 5.0), 1e-12);
  EXPECT_NEAR(summary.final_cost, Energy(problem), 1e-12);
  for (const auto& r : summary.iterations_report) {
    EXPECT_TRUE(std::isfinite(r.cost)) << "iteration " << r.iteration;
    EXPECT_TRUE(std::isfinite(r.max_gradient)) << "iteration " << r.iteration;
    EXPECT_LE(r.cost, summary.initial_cost);
  }
  if (minimizer == Minimizer::kGaussNewton) {
    // The very first line search had to reject alpha = 1 (x = 5) and alpha = 1/2 (x = 2.5).
    ASSERT_GE(summary.iterations_report.size(), 2u);
    EXPECT_EQ(summary.iterations_report[1].step_size, 0.25);
    EXPECT_GE(summary.iterations_report[1].line_search_evaluations, 3);
    EXPECT_GT(x, 2.0 - 1e-6);  // the halving line search converges onto the boundary
  }
}

INSTANTIATE_TEST_SUITE_P(
    Solver, RefusedRegion,
    ::testing::Combine(::testing::Values(Minimizer::kGaussNewton, Minimizer::kLevenbergMarquardt),
                       ::testing::Values(OneSided::kRefuse, OneSided::kNaN)),
    [](const ::testing::TestParamInfo<std::tuple<Minimizer, OneSided::Mode>>& info) {
      return std::string(std::get<0>(info.param) == Minimizer::kGaussNewton
                             ? "GaussNewton"
                             : "LevenbergMarquardt") +
             (std::get<1>(info.param) == OneSided::kRefuse ? "ReturnsFalse" : "ReturnsNaN");
    });

class BothMinimizers : public ::testing::TestWithParam<Minimizer> {};

TEST_P(BothMinimizers, InvalidInitialPointFailsAndLeavesParametersAlone) {
  double x = 3.0;  // already in the refused region
  ceres::Problem problem;
  problem.AddResidualBlock(new OneSided(5.0, 2.0, OneSided::kRefuse), nullptr, &x);
  SolverOptions options;
  options.minimizer = GetParam();
  const SolverSummary summary = formwork::Solve(problem, options);
  std::printf("%s: %s\n", summary.minimizer.c_str(), summary.termination.c_str());
  EXPECT_FALSE(summary.converged);
  EXPECT_EQ(summary.termination.rfind("failed: ", 0), 0u) << summary.termination;
  EXPECT_EQ(x, 3.0);
  EXPECT_EQ(summary.iterations, 0);
}

TEST_P(BothMinimizers, CallbackCancelsAndLeavesTheReportedIterate) {
  SpringLattice lattice(5, 5, 3, 0.6, 0.2, 0.35);
  int calls = 0;
  SolverOptions options;
  options.minimizer = GetParam();
  options.callback = [&](const formwork::IterationReport& report) {
    EXPECT_EQ(report.iteration, calls);
    ++calls;
    return report.iteration < 2;
  };
  const SolverSummary summary = formwork::Solve(lattice.problem, options);
  std::printf("%s: %s after %d iterations, F=%.12g\n", summary.minimizer.c_str(),
              summary.termination.c_str(), summary.iterations, summary.final_cost);
  EXPECT_FALSE(summary.converged);
  EXPECT_EQ(summary.termination, "cancelled");
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(summary.iterations, 2);
  ASSERT_EQ(summary.iterations_report.size(), 3u);
  // The parameters hold exactly the iterate the last callback saw.
  EXPECT_NEAR(Energy(lattice.problem), summary.iterations_report.back().cost,
              1e-12 * summary.initial_cost);
  EXPECT_NEAR(summary.final_cost, summary.iterations_report.back().cost,
              1e-12 * summary.initial_cost);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  for (double v : lattice.positions) ASSERT_TRUE(std::isfinite(v));
}

TEST_P(BothMinimizers, CancellingAtTheInitialPointChangesNothing) {
  SpringLattice lattice(3, 3, 3, 0.6, 0.2, 0.35);
  const std::vector<double> start = lattice.positions;
  SolverOptions options;
  options.minimizer = GetParam();
  options.callback = [](const formwork::IterationReport&) { return false; };
  const SolverSummary summary = formwork::Solve(lattice.problem, options);
  EXPECT_EQ(summary.termination, "cancelled");
  EXPECT_EQ(summary.iterations, 0);
  EXPECT_EQ(lattice.positions, start);
}

INSTANTIATE_TEST_SUITE_P(Solver, BothMinimizers,
                         ::testing::Values(Minimizer::kGaussNewton,
                                           Minimizer::kLevenbergMarquardt),
                         Name);

TEST(GaussNewton, RankDeficientNormalEquationsAreRegularizedAndReported) {
  // r = x0 - x1 - 1 fixes only the difference: J^T J = [[1, -1], [-1, 1]] is singular and the
  // plain Cholesky factorization fails; a tiny diagonal shift still gives the minimum F = 0.
  class Gap : public ceres::SizedCostFunction<1, 1, 1> {
   public:
    bool Evaluate(double const* const* p, double* r, double** j) const override {
      r[0] = p[0][0] - p[1][0] - 1.0;
      if (j != nullptr && j[0] != nullptr) j[0][0] = 1.0;
      if (j != nullptr && j[1] != nullptr) j[1][0] = -1.0;
      return true;
    }
  };
  double x0 = 0.0, x1 = 0.0;
  ceres::Problem problem;
  problem.AddResidualBlock(new Gap, nullptr, &x0, &x1);
  const SolverSummary summary = formwork::Solve(problem, SolverOptions());
  std::printf("rank deficient: %s iterations=%d lambda=%g x0-x1=%.15g\n",
              summary.termination.c_str(), summary.iterations,
              summary.iterations_report.size() > 1 ? summary.iterations_report[1].regularization
                                                   : -1.0,
              x0 - x1);
  EXPECT_TRUE(summary.converged) << summary.termination;
  ASSERT_GE(summary.iterations_report.size(), 2u);
  EXPECT_GT(summary.iterations_report[1].regularization, 0.0);
  EXPECT_LT(summary.iterations_report[1].regularization, 1e-6);
  EXPECT_NEAR(x0 - x1, 1.0, 1e-8);
  // The minimum-norm direction: the shift keeps x0 + x1 where it was.
  EXPECT_NEAR(x0 + x1, 0.0, 1e-12);
  EXPECT_TRUE(std::isfinite(x0) && std::isfinite(x1));
}

// The steps both fold tests below must take, with the fold refused by a cost function or by
// SolverOptions::point_is_admissible: b starts at x = 1, a sits at 0, the anchor pulls b to -5.
void ExpectTheStepsBackOffFromTheFold(const SolverSummary& summary, const double* b) {
  EXPECT_TRUE(summary.converged) << summary.termination;
  ASSERT_GE(summary.iterations_report.size(), 3u);
  // d = -3: alpha = 1 (b = -2) and 1/2 (b = -0.5) are refused, 1/4 (b = 0.25) is accepted,
  // and step c) does not halve further since F(b = 0.625) > F(b = 0.25) = 28.125.
  EXPECT_EQ(summary.iterations_report[1].step_size, 0.25);
  EXPECT_EQ(summary.iterations_report[1].line_search_evaluations, 4);
  EXPECT_NEAR(summary.iterations_report[1].cost, 28.125, 1e-12);
  // From b = 0.25, d = -2.25: only alpha = 1/16 (b = 0.109375) stays on the valid side.
  EXPECT_EQ(summary.iterations_report[2].step_size, 1.0 / 16);
  EXPECT_GT(b[0], 0.0);  // never at (or through) the inverted configuration
  EXPECT_LT(b[0], 1e-3);
  EXPECT_NEAR(summary.final_cost, 26.0, 1e-5);
}

TEST(GaussNewton, InvertedSpringConfigurationIsNeverAccepted) {
  // a fixed at 0, b at (1, 0, 0), an oriented spring of rest length 1 (refusing b_x <= a_x, the
  // analogue of an inverted triangle) and an anchor pulling b towards (-5, 0, 0). Unrefused,
  // the minimum would be at b_x = -2; every full Gauss-Newton step aims beyond a, so the line
  // search must back off each time. For b_x > 0, F = (b_x - 1)^2 + (b_x + 5)^2: b creeps
  // towards a and F towards 26, but b never reaches or crosses a.
  double a[3] = {0.0, 0.0, 0.0};
  double b[3] = {1.0, 0.0, 0.0};
  const double target[3] = {-5.0, 0.0, 0.0};
  const double orientation[3] = {1.0, 0.0, 0.0};
  ceres::Problem problem;
  problem.AddResidualBlock(new Spring(1.0, orientation), nullptr, a, b);
  problem.AddResidualBlock(new Anchor(target, 1.0), nullptr, b);
  problem.SetParameterBlockConstant(a);
  SolverOptions options;
  options.max_iterations = 200;
  const SolverSummary summary = formwork::Solve(problem, options);
  std::printf("inverted: %s iterations=%d b=(%g %g %g) F=%.12g\n", summary.termination.c_str(),
              summary.iterations, b[0], b[1], b[2], summary.final_cost);
  ExpectTheStepsBackOffFromTheFold(summary, b);
  EXPECT_EQ(b[1], 0.0);
  EXPECT_EQ(b[2], 0.0);
  EXPECT_NEAR(summary.final_cost, Energy(problem), 1e-12);
  EXPECT_EQ(a[0], 0.0);
}

// The same configuration with an unoriented spring and the orientation as
// SolverOptions::point_is_admissible instead of a refusing cost function: the line search must
// take the same steps (the hook rejects exactly the points the oriented spring refused), and it
// is asked before every evaluation, so no inadmissible point is ever evaluated.
TEST(GaussNewton, PointIsAdmissibleRejectsTrialPointsLikeARefusingCostFunction) {
  double a[3] = {0.0, 0.0, 0.0};
  double b[3] = {1.0, 0.0, 0.0};
  const double target[3] = {-5.0, 0.0, 0.0};
  ceres::Problem problem;
  problem.AddResidualBlock(new Spring(1.0), nullptr, a, b);
  problem.AddResidualBlock(new Anchor(target, 1.0), nullptr, b);
  problem.SetParameterBlockConstant(a);
  SolverOptions options;
  options.max_iterations = 200;
  int asked = 0, rejected = 0;
  options.point_is_admissible = [&] {
    ++asked;
    if (b[0] > a[0]) return true;
    ++rejected;
    return false;
  };
  const SolverSummary summary = formwork::Solve(problem, options);
  std::printf("admissible hook: %s iterations=%d b_x=%g F=%.12g asked=%d rejected=%d\n",
              summary.termination.c_str(), summary.iterations, b[0], summary.final_cost, asked, rejected);
  ExpectTheStepsBackOffFromTheFold(summary, b);
  EXPECT_GT(rejected, 0);
  EXPECT_GT(asked, rejected);
}

TEST(GaussNewton, AnInadmissibleInitialPointFailsWithoutMoving) {
  double x[3] = {1.0, 2.0, 3.0};
  const double target[3] = {0.0, 0.0, 0.0};
  ceres::Problem problem;
  problem.AddResidualBlock(new Anchor(target, 1.0), nullptr, x);
  SolverOptions options;
  options.point_is_admissible = [] { return false; };
  const SolverSummary summary = formwork::Solve(problem, options);
  std::printf("inadmissible start: %s\n", summary.termination.c_str());
  EXPECT_FALSE(summary.converged);
  EXPECT_EQ(summary.termination.rfind("failed", 0), 0u) << summary.termination;
  EXPECT_EQ(summary.iterations, 0);
  EXPECT_EQ(x[0], 1.0);
  EXPECT_EQ(x[1], 2.0);
  EXPECT_EQ(x[2], 3.0);
}

}  // namespace
