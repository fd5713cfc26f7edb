// SPDX-License-Identifier: MIT
// formwork::Solve on problems with known minima: linear least squares (Gauss-Newton is exact
// in one step, thesis 2.2.1), Rosenbrock and an exponential fit (both minimizers), constant and
// manifold parameter blocks, per-group energies, the reuse of CHOLMOD's symbolic analysis, and
// Gauss-Newton's own evaluator against Ceres' Jacobian (loss functions, manifolds).
#include <ceres/sized_cost_function.h>
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "formwork/error.h"
#include "formwork/solver.h"
#include "test_problems.h"

namespace {

using formwork::NamedResidualGroup;
using formwork::SolverOptions;
using formwork::SolverSummary;
using Minimizer = formwork::SolverOptions::Minimizer;
using namespace formwork_test;

void ExpectFiniteReports(const SolverSummary& summary) {
  EXPECT_TRUE(std::isfinite(summary.initial_cost));
  EXPECT_TRUE(std::isfinite(summary.final_cost));
  EXPECT_LE(summary.final_cost, summary.initial_cost * (1 + 1e-14));
  for (const auto& r : summary.iterations_report) {
    EXPECT_TRUE(std::isfinite(r.cost)) << "iteration " << r.iteration;
    EXPECT_TRUE(std::isfinite(r.max_gradient)) << "iteration " << r.iteration;
    EXPECT_TRUE(std::isfinite(r.step_size)) << "iteration " << r.iteration;
    EXPECT_TRUE(std::isfinite(r.step_norm)) << "iteration " << r.iteration;
    for (const auto& e : r.block_energies) EXPECT_TRUE(std::isfinite(e.second)) << e.first;
  }
}

void Print(const char* what, const SolverSummary& s) {
  std::printf("%s: %s termination=%s iterations=%d F0=%.6g F=%.6g symbolic=%d numeric=%d %.4fs\n",
              what, s.minimizer.c_str(), s.termination.c_str(), s.iterations, s.initial_cost,
              s.final_cost, s.symbolic_factorizations, s.numeric_factorizations, s.seconds);
}

// A chain of 3D points with random offsets c between neighbours and random soft anchors: a
// linear least-squares problem. The reference solution comes from dense normal equations
// built here from the same data, independently of Ceres and CHOLMOD.
TEST(GaussNewton, LinearLeastSquaresIsSolvedExactlyInOneIteration) {
  constexpr int kPoints = 12;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> x(3 * kPoints, 0.0), offsets(3 * (kPoints - 1)), targets(3 * kPoints);
  for (double& v : offsets) v = uniform(rng);
  for (double& v : targets) v = 5 * uniform(rng);
  const double weights[] = {2.0, 0.5};  // anchors on the first and last point only

  ceres::Problem problem;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3 * (kPoints - 1) + 6, 3 * kPoints);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(a.rows());
  for (int i = 0; i + 1 < kPoints; ++i) {
    problem.AddResidualBlock(new Difference(&offsets[3 * i]), nullptr, &x[3 * i], &x[3 * i + 3]);
    for (int k = 0; k < 3; ++k) {
      a(3 * i + k, 3 * i + k) = 1.0;
      a(3 * i + k, 3 * i + 3 + k) = -1.0;
      b(3 * i + k) = offsets[3 * i + k];
    }
  }
  const int anchored[] = {0, kPoints - 1};
  for (int n = 0; n < 2; ++n) {
    const int v = anchored[n];
    problem.AddResidualBlock(new Anchor(&targets[3 * v], weights[n]), nullptr, &x[3 * v]);
    for (int k = 0; k < 3; ++k) {
      a(3 * (kPoints - 1) + 3 * n + k, 3 * v + k) = weights[n];
      b(3 * (kPoints - 1) + 3 * n + k) = weights[n] * targets[3 * v + k];
    }
  }
  const Eigen::VectorXd expected = (a.transpose() * a).ldlt().solve(a.transpose() * b);

  SolverOptions options;
  const SolverSummary summary = formwork::Solve(problem, options);
  Print("linear", summary);
  EXPECT_TRUE(summary.converged);
  EXPECT_EQ(summary.termination, "gradient");
  EXPECT_EQ(summary.iterations, 1);
  ASSERT_EQ(summary.iterations_report.size(), 2u);
  EXPECT_EQ(summary.iterations_report[1].step_size, 1.0);
  EXPECT_EQ(summary.iterations_report[1].regularization, 0.0);
  for (int i = 0; i < 3 * kPoints; ++i) EXPECT_NEAR(x[i], expected(i), 1e-10) << i;
  EXPECT_NEAR(summary.final_cost, (a * expected - b).squaredNorm(), 1e-10);
  EXPECT_NEAR(summary.final_cost, Energy(problem), 1e-12);
  ExpectFiniteReports(summary);
}

class BothMinimizers : public ::testing::TestWithParam<Minimizer> {};

TEST_P(BothMinimizers, RosenbrockConvergesToItsMinimum) {
  double x[2] = {-1.2, 1.0};
  ceres::Problem problem;
  problem.AddResidualBlock(new Rosenbrock, nullptr, x);
  SolverOptions options;
  options.minimizer = GetParam();
  options.max_iterations = 200;
  const SolverSummary summary = formwork::Solve(problem, options);
  Print("rosenbrock", summary);
  EXPECT_TRUE(summary.converged) << summary.termination;
  EXPECT_NEAR(x[0], 1.0, 1e-6);
  EXPECT_NEAR(x[1], 1.0, 1e-6);
  EXPECT_LT(summary.final_cost, 1e-12);
  EXPECT_NEAR(summary.initial_cost, 24.2, 1e-9);  // F = (10 (1 - 1.44))^2 + 2.2^2, no 1/2
  ExpectFiniteReports(summary);
}

TEST_P(BothMinimizers, ExponentialFitRecoversExactParameters) {
  // Noise-free data from y = exp(0.3 t + 0.1): the minimum is F = 0 at (0.3, 0.1).
  double mc[2] = {0.0, 0.0};
  ceres::Problem problem;
  for (int i = 0; i < 40; ++i) {
    const double t = 0.1 * i;
    problem.AddResidualBlock(new ExponentialResidual(t, std::exp(0.3 * t + 0.1)), nullptr, mc);
  }
  SolverOptions options;
  options.minimizer = GetParam();
  const SolverSummary summary = formwork::Solve(problem, options);
  Print("exponential", summary);
  EXPECT_TRUE(summary.converged) << summary.termination;
  EXPECT_NEAR(mc[0], 0.3, 1e-7);
  EXPECT_NEAR(mc[1], 0.1, 1e-7);
  EXPECT_LT(summary.final_cost, 1e-12);
  ExpectFiniteReports(summary);
}

TEST(Minimizers, AgreeOnANoisyExponentialFit) {
  // Non-zero residual at the minimum: GN converges linearly here; both must find the same point.
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<std::pair<double, double>> data;
  for (int i = 0; i < 60; ++i) {
    const double t = 0.05 * i;
    data.emplace_back(t, std::exp(0.3 * t + 0.1) + noise(rng));
  }
  double result[2][2];
  const Minimizer minimizers[] = {Minimizer::kGaussNewton, Minimizer::kLevenbergMarquardt};
  for (int m = 0; m < 2; ++m) {
    double* mc = result[m];
    mc[0] = 1.0;
    mc[1] = -1.0;
    ceres::Problem problem;
    for (const auto& [t, y] : data) {
      problem.AddResidualBlock(new ExponentialResidual(t, y), nullptr, mc);
    }
    SolverOptions options;
    options.minimizer = minimizers[m];
    options.max_iterations = 200;
    const SolverSummary summary = formwork::Solve(problem, options);
    Print("noisy exponential", summary);
    EXPECT_TRUE(summary.converged) << summary.termination;
    EXPECT_GT(summary.final_cost, 1e-3);  // the noise cannot be fitted away
    ExpectFiniteReports(summary);
  }
  EXPECT_NEAR(result[0][0], result[1][0], 1e-6);
  EXPECT_NEAR(result[0][1], result[1][1], 1e-6);
  EXPECT_NEAR(result[0][0], 0.3, 0.05);
}

TEST_P(BothMinimizers, ConstantBlocksDoNotMoveAndTheRestInterpolates) {
  // Zero-rest-length chain between two constant end points: the minimum puts the interior
  // points evenly on the segment.
  constexpr int kPoints = 9;
  std::vector<double> x(3 * kPoints, 0.0);
  const double end[3] = {8.0, -4.0, 2.0};
  for (int k = 0; k < 3; ++k) x[3 * (kPoints - 1) + k] = end[k];
  for (int i = 1; i + 1 < kPoints; ++i) x[3 * i + 1] = 3.0 * (i % 2 == 0 ? 1 : -1);
  const double zero[3] = {0.0, 0.0, 0.0};
  ceres::Problem problem;
  for (int i = 0; i + 1 < kPoints; ++i) {
    problem.AddResidualBlock(new Difference(zero), nullptr, &x[3 * i], &x[3 * i + 3]);
  }
  problem.SetParameterBlockConstant(&x[0]);
  problem.SetParameterBlockConstant(&x[3 * (kPoints - 1)]);
  SolverOptions options;
  options.minimizer = GetParam();
  const SolverSummary summary = formwork::Solve(problem, options);
  Print("constant blocks", summary);
  EXPECT_TRUE(summary.converged) << summary.termination;
  EXPECT_EQ(x[0], 0.0);
  EXPECT_EQ(x[1], 0.0);
  EXPECT_EQ(x[2], 0.0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(x[3 * (kPoints - 1) + k], end[k]);
  // Gauss-Newton's first step is exact (linear problem); Levenberg-Marquardt's damped steps
  // stop on 2.47 once F no longer changes, i.e. with x accurate to about sqrt(eps_F).
  const double tolerance = GetParam() == Minimizer::kGaussNewton ? 1e-10 : 1e-5;
  for (int i = 1; i + 1 < kPoints; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(x[3 * i + k], end[k] * i / (kPoints - 1), tolerance) << i << "," << k;
    }
  }
  ExpectFiniteReports(summary);
}

TEST_P(BothMinimizers, ManifoldKeepsItsConstantCoordinate) {
  // Coordinate 1 of the block is held by a SubsetManifold: the tangent space is 2D, the
  // solver must step in it and never change coordinate 1.
  double x[3] = {1.0, 7.0, -2.0};
  const double target[3] = {4.0, 0.0, 5.0};
  ceres::Problem problem;
  problem.AddResidualBlock(new Anchor(target, 1.0), nullptr, x);
  problem.SetManifold(x, new ceres::SubsetManifold(3, {1}));
  SolverOptions options;
  options.minimizer = GetParam();
  const SolverSummary summary = formwork::Solve(problem, options);
  EXPECT_TRUE(summary.converged) << summary.termination;
  // Non-zero residual at the minimum: LM's x is accurate to about sqrt(eps_F) (see above).
  const double tolerance = GetParam() == Minimizer::kGaussNewton ? 1e-10 : 1e-5;
  EXPECT_NEAR(x[0], 4.0, tolerance);
  EXPECT_EQ(x[1], 7.0);
  EXPECT_NEAR(x[2], 5.0, tolerance);
  EXPECT_NEAR(summary.final_cost, 49.0, 1e-8);
}

TEST_P(BothMinimizers, GroupEnergiesSumToTheTotalCost) {
  SpringLattice lattice(4, 4, 3, 0.7, 0.3, 0.2);
  const std::vector<NamedResidualGroup> groups = {{"springs", lattice.springs},
                                                  {"anchors", lattice.anchors}};
  SolverOptions options;
  options.minimizer = GetParam();
  const SolverSummary summary = formwork::Solve(lattice.problem, options, groups);
  Print("groups", summary);
  EXPECT_TRUE(summary.converged) << summary.termination;
  int reports_with_energies = 0;
  for (const auto& r : summary.iterations_report) {
    if (r.block_energies.empty()) continue;
    ++reports_with_energies;
    ASSERT_EQ(r.block_energies.size(), 2u);
    EXPECT_EQ(r.block_energies[0].first, "springs");
    EXPECT_EQ(r.block_energies[1].first, "anchors");
    EXPECT_GT(r.block_energies[0].second, 0.0);
    EXPECT_GT(r.block_energies[1].second, 0.0);
    EXPECT_NEAR(r.block_energies[0].second + r.block_energies[1].second, r.cost,
                1e-12 * (1 + r.cost))
        << "iteration " << r.iteration;
  }
  // Gauss-Newton measures them on every iteration, Levenberg-Marquardt at the returned point.
  if (GetParam() == Minimizer::kGaussNewton) {
    EXPECT_EQ(reports_with_energies, static_cast<int>(summary.iterations_report.size()));
  } else {
    EXPECT_EQ(reports_with_energies, 1);
    EXPECT_FALSE(summary.iterations_report.back().block_energies.empty());
  }
  const auto& last = summary.iterations_report.back();
  ASSERT_EQ(last.block_energies.size(), 2u);
  EXPECT_NEAR(last.block_energies[0].second + last.block_energies[1].second,
              Energy(lattice.problem), 1e-12 * (1 + summary.final_cost));
  ExpectFiniteReports(summary);
}

// The pattern energies use for shared per-iteration work (normals, areas): an
// EvaluationCallback computes s_i = x_i^2 once per evaluation point, the cost functions only
// read it. If the solver evaluated without preparing (e.g. a stale cache in the line search),
// the residuals would not match x and the minimum x_i = sqrt(t_i) would not be found.
class SquareCache : public ceres::EvaluationCallback {
 public:
  explicit SquareCache(const std::vector<double>* x) : x_(x), squares_(x->size()) {}
  void PrepareForEvaluation(bool /*evaluate_jacobians*/, bool new_evaluation_point) override {
    ++calls;
    if (!new_evaluation_point) return;
    for (size_t i = 0; i < x_->size(); ++i) squares_[i] = (*x_)[i] * (*x_)[i];
  }
  double square(size_t i) const { return squares_[i]; }
  int calls = 0;

 private:
  const std::vector<double>* x_;
  std::vector<double> squares_;
};

class CachedSquare : public ceres::SizedCostFunction<1, 1> {
 public:
  CachedSquare(const SquareCache* cache, size_t index, double target)
      : cache_(cache), index_(index), target_(target) {}
  bool Evaluate(double const* const* p, double* r, double** jacobians) const override {
    r[0] = cache_->square(index_) - target_;
    if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = 2.0 * p[0][0];
    return true;
  }

 private:
  const SquareCache* cache_;
  size_t index_;
  double target_;
};

TEST_P(BothMinimizers, SharedQuantitiesFromAnEvaluationCallbackStayCurrent) {
  std::vector<double> x = {3.0, 0.5, 1.0, 4.0};
  const std::vector<double> targets = {2.0, 9.0, 0.25, 5.0};
  SquareCache cache(&x);
  ceres::Problem::Options problem_options;
  problem_options.evaluation_callback = &cache;
  ceres::Problem problem(problem_options);
  for (size_t i = 0; i < x.size(); ++i) {
    problem.AddResidualBlock(new CachedSquare(&cache, i, targets[i]), nullptr, &x[i]);
  }
  SolverOptions options;
  options.minimizer = GetParam();
  const SolverSummary summary = formwork::Solve(problem, options);
  Print("evaluation callback", summary);
  EXPECT_TRUE(summary.converged) << summary.termination;
  for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], std::sqrt(targets[i]), 1e-7) << i;
  EXPECT_LT(summary.final_cost, 1e-12);
  EXPECT_GT(cache.calls, summary.iterations);
}

TEST_P(BothMinimizers, AllBlocksConstantIsAlreadyConverged) {
  double x[2] = {-1.2, 1.0};
  ceres::Problem problem;
  const ceres::ResidualBlockId id = problem.AddResidualBlock(new Rosenbrock, nullptr, x);
  problem.SetParameterBlockConstant(x);
  SolverOptions options;
  options.minimizer = GetParam();
  const SolverSummary summary = formwork::Solve(problem, options, {{"rosenbrock", {id}}});
  EXPECT_TRUE(summary.converged);
  EXPECT_EQ(summary.termination, "gradient");
  EXPECT_EQ(summary.iterations, 0);
  EXPECT_EQ(x[0], -1.2);
  EXPECT_EQ(x[1], 1.0);
  EXPECT_NEAR(summary.final_cost, 24.2, 1e-12);
  ASSERT_EQ(summary.iterations_report.size(), 1u);
  ASSERT_EQ(summary.iterations_report[0].block_energies.size(), 1u);
  EXPECT_NEAR(summary.iterations_report[0].block_energies[0].second, 24.2, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Solver, BothMinimizers,
                         ::testing::Values(Minimizer::kGaussNewton,
                                           Minimizer::kLevenbergMarquardt),
                         [](const ::testing::TestParamInfo<Minimizer>& info) {
                           return info.param == Minimizer::kGaussNewton
                                      ? std::string("GaussNewton")
                                      : std::string("LevenbergMarquardt");
                         });

TEST(GaussNewton, SymbolicAnalysisIsDoneOncePerSolve) {
  SpringLattice lattice(6, 5, 4, 0.8, 0.5, 0.35);
  SolverOptions options;
  options.max_iterations = 200;
  const SolverSummary summary = formwork::Solve(lattice.problem, options);
  Print("symbolic reuse", summary);
  EXPECT_TRUE(summary.converged) << summary.termination;
  EXPECT_GE(summary.iterations, 4);
  EXPECT_EQ(summary.symbolic_factorizations, 1);
  // One numeric factorization per step (no regularization was needed on this problem).
  EXPECT_EQ(summary.numeric_factorizations, summary.iterations);
  for (const auto& r : summary.iterations_report) EXPECT_EQ(r.regularization, 0.0);
  // The report's cost is the energy left in the user's memory.
  EXPECT_NEAR(summary.final_cost, Energy(lattice.problem), 1e-12 * summary.final_cost);
  // Costs never increase, and each report matches its step.
  for (size_t i = 1; i < summary.iterations_report.size(); ++i) {
    const auto& r = summary.iterations_report[i];
    EXPECT_LE(r.cost, summary.iterations_report[i - 1].cost);
    EXPECT_GT(r.step_size, 0.0);
    EXPECT_LE(r.step_size, 1.0);
    EXPECT_GT(r.step_norm, 0.0);
    EXPECT_GE(r.line_search_evaluations, 1);
    EXPECT_GT(r.factor_seconds, 0.0);
  }
  ExpectFiniteReports(summary);
}

TEST(GaussNewton, StopsAtMaxIterations) {
  double x[2] = {-1.2, 1.0};
  ceres::Problem problem;
  problem.AddResidualBlock(new Rosenbrock, nullptr, x);
  SolverOptions options;
  options.max_iterations = 1;
  const SolverSummary summary = formwork::Solve(problem, options);
  EXPECT_FALSE(summary.converged);
  EXPECT_EQ(summary.termination, "max_iterations");
  EXPECT_EQ(summary.iterations, 1);
  EXPECT_EQ(summary.iterations_report.size(), 2u);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
}

TEST(Solver, RejectsInvalidOptionsAndForeignResidualBlocks) {
  double x[2] = {0.0, 0.0};
  ceres::Problem problem;
  problem.AddResidualBlock(new Rosenbrock, nullptr, x);
  SolverOptions options;
  options.max_iterations = -1;
  EXPECT_THROW(formwork::Solve(problem, options), formwork::Error);
  options = SolverOptions();
  options.num_threads = 0;
  EXPECT_THROW(formwork::Solve(problem, options), formwork::Error);
  options = SolverOptions();
  options.function_tolerance = std::nan("");
  EXPECT_THROW(formwork::Solve(problem, options), formwork::Error);

  double y[2] = {0.0, 0.0};
  ceres::Problem other;
  const ceres::ResidualBlockId foreign = other.AddResidualBlock(new Rosenbrock, nullptr, y);
  try {
    formwork::Solve(problem, SolverOptions(), {{"stray", {foreign}}});
    ADD_FAILURE() << "a residual block of another problem was accepted";
  } catch (const formwork::Error& e) {
    EXPECT_NE(std::string(e.what()).find("stray"), std::string::npos) << e.what();
  }
  EXPECT_EQ(x[0], 0.0);  // nothing was solved
}

// The Gauss-Newton minimizer evaluates the problem itself (not through Problem::Evaluate):
// with loss functions, a non-linear manifold, a subset manifold and constant blocks, its first
// step must still be exactly the Gauss-Newton step built from Ceres' own residuals and
// Jacobian, d = -(J^T J)^-1 J^T f, and its initial F and max |J^T f| Ceres' values.
TEST(GaussNewton, StepMatchesCeresJacobianWithLossFunctionsAndManifolds) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<std::array<double, 3>> points(6);
  for (auto& p : points) p = {uniform(random), uniform(random), 1.0 + uniform(random)};
  std::array<double, 3> direction = {0.6, 0.0, 0.8};  // on the unit sphere
  ceres::Problem problem;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    problem.AddResidualBlock(new Spring(0.7), i % 2 == 0 ? new ceres::HuberLoss(0.1) : nullptr,
                             points[i].data(), points[i + 1].data());
  }
  const double target[3] = {0.2, -0.3, 0.5};
  for (size_t i = 0; i < points.size(); i += 2) {
    problem.AddResidualBlock(new Anchor(target, 0.5), new ceres::CauchyLoss(0.3), points[i].data());
  }
  for (size_t i = 1; i < points.size(); i += 2) {
    problem.AddResidualBlock(new Difference(target), nullptr, points[i].data(), direction.data());
  }
  problem.SetManifold(direction.data(), new ceres::SphereManifold<3>());
  problem.SetManifold(points[1].data(), new ceres::SubsetManifold(3, {2}));
  problem.SetParameterBlockConstant(points[4].data());
  const std::array<double, 3> constant = points[4];

  // Ceres' view at the initial point, over the free blocks in the problem's order.
  std::vector<double*> blocks;
  problem.GetParameterBlocks(&blocks);
  ceres::Problem::EvaluateOptions evaluate;
  for (double* b : blocks) {
    if (!problem.IsParameterBlockConstant(b)) evaluate.parameter_blocks.push_back(b);
  }
  double cost = 0.0;
  std::vector<double> residuals, gradient;
  ceres::CRSMatrix crs;
  ASSERT_TRUE(problem.Evaluate(evaluate, &cost, &residuals, &gradient, &crs));
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) jacobian(r, crs.cols[k]) = crs.values[k];
  }
  const Eigen::Map<const Eigen::VectorXd> f(residuals.data(), residuals.size());
  const Eigen::VectorXd d = -(jacobian.transpose() * jacobian).ldlt().solve(jacobian.transpose() * f);
  double max_gradient = 0.0;
  for (double g : gradient) max_gradient = std::max(max_gradient, std::abs(g));

  SolverOptions options;
  options.max_iterations = 1;
  const SolverSummary summary = formwork::Solve(problem, options);
  Print("loss and manifolds", summary);
  ASSERT_EQ(summary.iterations_report.size(), 2u);
  EXPECT_NEAR(summary.iterations_report[0].cost, 2.0 * cost, 1e-12 * cost);
  EXPECT_NEAR(summary.iterations_report[0].max_gradient, max_gradient, 1e-12 * max_gradient);
  const auto& step = summary.iterations_report[1];
  EXPECT_EQ(step.regularization, 0.0);
  EXPECT_NEAR(step.step_norm, step.step_size * d.norm(), 1e-9 * d.norm());
  EXPECT_LT(step.cost, summary.iterations_report[0].cost);
  // The sphere manifold keeps its block on the sphere; the constant block never moves.
  EXPECT_NEAR(std::hypot(direction[0], direction[1], direction[2]), 1.0, 1e-12);
  EXPECT_EQ(points[4], constant);
}

// Above 2000 parameter blocks CHOLMOD's ordering is computed by METIS on the block graph
// (cholmod_normal_equations.cc), and the evaluator splits the residual blocks over threads:
// one and two threads must take the same steps (up to summation order) with one analysis.
TEST(GaussNewton, LargeProblemGivesTheSameStepsOnOneAndTwoThreads) {
  std::vector<SolverSummary> summaries;
  for (int threads : {1, 2}) {
    SpringLattice lattice(26, 26, 3, 0.8, 0.5, 0.35);
    ASSERT_GE(lattice.num_vertices, 2000);
    SolverOptions options;
    options.max_iterations = 6;
    options.num_threads = threads;
    summaries.push_back(formwork::Solve(lattice.problem, options));
    Print(threads == 1 ? "large lattice, 1 thread" : "large lattice, 2 threads", summaries.back());
    EXPECT_EQ(summaries.back().symbolic_factorizations, 1);
    ExpectFiniteReports(summaries.back());
  }
  ASSERT_EQ(summaries[0].iterations_report.size(), summaries[1].iterations_report.size());
  for (size_t i = 0; i < summaries[0].iterations_report.size(); ++i) {
    const auto& a = summaries[0].iterations_report[i];
    const auto& b = summaries[1].iterations_report[i];
    EXPECT_NEAR(a.cost, b.cost, 1e-10 * a.cost) << "iteration " << i;
    EXPECT_EQ(a.step_size, b.step_size) << "iteration " << i;
    EXPECT_EQ(a.regularization, 0.0);
  }
  EXPECT_LT(summaries[0].final_cost, 0.5 * summaries[0].initial_cost);
}

// A residual block that is always 0 with a zero Jacobian (like the orientation guard of
// planar deformation) contributes nothing to J^T f or J^T J; the evaluator skips its assembly,
// so adding such blocks must leave every iterate bit for bit as it was (one thread: the same
// summation order).
class ZeroVeto final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    residuals[0] = 0.0 * (parameters[0][0] - parameters[1][0]);
    if (jacobians != nullptr) {
      for (int i = 0; i < 2; ++i) {
        if (jacobians[i] != nullptr) std::fill(jacobians[i], jacobians[i] + 3, 0.0);
      }
    }
    return true;
  }
};

TEST(GaussNewton, ZeroJacobianBlocksLeaveTheIteratesUnchanged) {
  std::vector<SolverSummary> summaries;
  std::vector<std::vector<double>> solutions;
  for (bool vetoes : {false, true}) {
    SpringLattice lattice(14, 12, 2, 0.8, 0.5, 0.35);
    if (vetoes) {
      for (int v = 0; v + 1 < lattice.num_vertices; v += 2) {
        lattice.problem.AddResidualBlock(new ZeroVeto, nullptr, &lattice.positions[3 * v],
                                         &lattice.positions[3 * v + 3]);
      }
    }
    SolverOptions options;
    options.max_iterations = 5;
    options.num_threads = 1;
    summaries.push_back(formwork::Solve(lattice.problem, options));
    solutions.push_back(lattice.positions);
    Print(vetoes ? "lattice with zero blocks" : "lattice", summaries.back());
  }
  ASSERT_EQ(summaries[0].iterations_report.size(), summaries[1].iterations_report.size());
  ASSERT_GE(summaries[0].iterations, 2);
  for (size_t i = 0; i < summaries[0].iterations_report.size(); ++i) {
    EXPECT_EQ(summaries[0].iterations_report[i].cost, summaries[1].iterations_report[i].cost) << "iteration " << i;
    EXPECT_EQ(summaries[0].iterations_report[i].step_size, summaries[1].iterations_report[i].step_size);
  }
  EXPECT_EQ(solutions[0], solutions[1]);
  EXPECT_LT(summaries[0].final_cost, 0.5 * summaries[0].initial_cost);
}

// CHOLMOD's factorizations of small problems run the BLAS on one thread and CHOLMOD's OpenMP
// regions serially (cholmod_normal_equations.cc); both are process-wide settings, so the
// caller's values must be back after every step and after the solve.
TEST(GaussNewton, SolveRestoresTheBlasAndOpenMpThreadSettings) {
  using SetInt = void (*)(int);
  using GetInt = int (*)();
  const auto set_blas = reinterpret_cast<SetInt>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  const auto get_blas = reinterpret_cast<GetInt>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  const auto set_levels = reinterpret_cast<SetInt>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"));
  const auto get_levels = reinterpret_cast<GetInt>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels"));
  if (set_blas == nullptr || get_blas == nullptr || set_levels == nullptr || get_levels == nullptr) {
    GTEST_SKIP() << "the BLAS is not OpenBLAS or OpenMP is not loaded";
  }
  const int blas_before = get_blas();
  const int levels_before = get_levels();
  set_blas(2);
  set_levels(3);
  SpringLattice lattice(26, 26, 3, 0.8, 0.5, 0.35);
  SolverOptions options;
  options.max_iterations = 3;
  options.num_threads = 2;
  std::vector<std::pair<int, int>> seen;
  options.callback = [&](const formwork::IterationReport&) {
    seen.emplace_back(get_blas(), get_levels());
    return true;
  };
  const SolverSummary summary = formwork::Solve(lattice.problem, options);
  Print("settings restored", summary);
  EXPECT_GE(summary.numeric_factorizations, 1);
  EXPECT_EQ(get_blas(), 2);
  EXPECT_EQ(get_levels(), 3);
  ASSERT_GE(seen.size(), 2u);
  for (const auto& s : seen) {
    EXPECT_EQ(s.first, 2);
    EXPECT_EQ(s.second, 3);
  }
  set_blas(blas_before);
  set_levels(levels_before);
}

}  // namespace
