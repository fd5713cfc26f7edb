// SPDX-License-Identifier: MIT
// The inexact Gauss-Newton linear solve (SolverOptions::LinearSolver::kSparsifiedCg) on a real
// J^T J: conformal, areal and principal-curvature energies on a deformed icosphere, whose
// curvature term couples two rings. The sparsified preconditioner B is positive definite and
// dominates A = J^T J (B - A positive semidefinite), CG solves A d = b to its tolerance like a
// dense solve, a deformation with the option reaches the exact path's F, and a CG budget of
// one iteration with a tiny tolerance falls back to the exact factorization (and the rest of
// the solve takes exact steps).
#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "build_tree_plugins.h"
#include "formwork/energy_problem.h"
#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/solver.h"
#include "residual_evaluator.h"
#include "solver_internal.h"
#include "sparsified_cg_normal_equations.h"
#include "sparsified_preconditioner.h"

namespace formwork {
namespace {

using internal::FreeParameters;
using internal::ResidualEvaluator;

// Three energies on an icosphere (level 2: 162 vertices) whose positions are a smooth
// non-rigid deformation of the sphere, two vertices held; the curvature weight makes the
// two-ring part of J^T J matter.
struct CurvatureProblem {
  Mesh sphere = MakeIcosphere(1.0, 2);
  Positions x;
  std::unique_ptr<EnergyProblem> energies;

  explicit CurvatureProblem(double curvature_weight = 1.0) {
    x = sphere.positions();
    for (int v = 0; v < x.rows(); ++v) {
      const double z = x(v, 2);
      x(v, 0) *= 1.0 + 0.3 * z;
      x(v, 1) *= 1.0 - 0.2 * z * z;
    }
    energies = std::make_unique<EnergyProblem>(sphere, x.data(), nullptr, 1);
    energies->Add("conformal", testing::MakeBuildTreeEnergyBlock("energy.conformal", {{"weight", 1.0}}), {});
    energies->Add("areal", testing::MakeBuildTreeEnergyBlock("energy.areal", {{"weight", 1.0}}), {});
    energies->Add("curvature",
                  testing::MakeBuildTreeEnergyBlock("energy.curvature", {{"weight", curvature_weight}}), {});
    energies->SetConstant(0);
    energies->SetConstant(sphere.num_vertices() - 1);
  }
};

// The problem's J^T J at its current point, with the evaluator that gives its pattern.
struct EvaluatedNormalEquations {
  CurvatureProblem problem;
  FreeParameters free{problem.energies->problem()};
  ResidualEvaluator evaluator{problem.energies->problem(), free, 1};
  ResidualEvaluator::NormalEquations equations;
  bool evaluated = evaluator.Evaluate(&equations);
  int n = evaluator.num_columns();
};

// The symmetric matrix stored as its upper triangle on (starts, rows), densely.
Eigen::MatrixXd Dense(int n, const std::vector<int>& starts, const std::vector<int>& rows,
                      const std::vector<double>& values) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int c = 0; c < n; ++c) {
    for (int k = starts[c]; k < starts[c + 1]; ++k) {
      a(rows[k], c) = values[k];
      a(c, rows[k]) = values[k];
    }
  }
  return a;
}

TEST(SparsifiedPreconditioner, IsPositiveDefiniteAndDominatesARealJtJ) {
  EvaluatedNormalEquations e;
  ASSERT_TRUE(e.evaluated);
  CurvatureProblem& p = e.problem;
  const FreeParameters& free = e.free;
  const ResidualEvaluator& evaluator = e.evaluator;
  const ResidualEvaluator::NormalEquations& equations = e.equations;
  const int n = e.n;

  const auto pairs = internal::NarrowStencilBlockPairs(p.energies->problem(), free);
  // The face pairs are the mesh's edges between free vertices (two vertices are held).
  EXPECT_GT(pairs.size(), 400u);
  EXPECT_LE(pairs.size(), static_cast<size_t>(3 * p.sphere.num_vertices()));
  internal::SparsifiedPreconditioner preconditioner(1);
  preconditioner.SetPattern(n, evaluator.column_starts(), evaluator.row_indices(), evaluator.block_starts(),
                            pairs);
  std::string error;
  ASSERT_TRUE(preconditioner.Factorize(equations.jtj.data(), &error)) << error;
  EXPECT_GT(preconditioner.num_dropped_entries(), 0u);
  EXPECT_LT(preconditioner.row_indices().size(), evaluator.row_indices().size());

  const Eigen::MatrixXd a = Dense(n, evaluator.column_starts(), evaluator.row_indices(), equations.jtj);
  const Eigen::MatrixXd b =
      Dense(n, preconditioner.column_starts(), preconditioner.row_indices(), preconditioner.values());
  const double scale = a.diagonal().maxCoeff();
  const Eigen::VectorXd a_eigen = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues();
  const Eigen::VectorXd b_eigen = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(b).eigenvalues();
  const Eigen::VectorXd gap = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(b - a).eigenvalues();
  std::printf("n %d, max diag(A) %.4g: eig(A) in [%.4g, %.4g], eig(B) in [%.4g, %.4g], min eig(B - A) %.3g, "
              "B keeps %zu of %zu upper entries\n",
              n, scale, a_eigen.minCoeff(), a_eigen.maxCoeff(), b_eigen.minCoeff(), b_eigen.maxCoeff(),
              gap.minCoeff(), preconditioner.row_indices().size(), evaluator.row_indices().size());
  EXPECT_GT(a_eigen.minCoeff(), 0.0);
  EXPECT_GT(b_eigen.minCoeff(), 0.0);
  EXPECT_GE(gap.minCoeff(), -1e-12 * scale);  // B - A is PSD up to rounding
  // Hence the eigenvalues of B^-1 A lie in (0, 1]: the generalized problem A v = lambda B v.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> pencil(a, b);
  std::printf("eig(B^-1 A) in [%.4g, %.4g]\n", pencil.eigenvalues().minCoeff(), pencil.eigenvalues().maxCoeff());
  EXPECT_GT(pencil.eigenvalues().minCoeff(), 0.0);
  EXPECT_LE(pencil.eigenvalues().maxCoeff(), 1.0 + 1e-10);

  // Apply is B^-1.
  Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0), z(n);
  ASSERT_TRUE(preconditioner.Apply(r.data(), z.data()));
  EXPECT_LE((b * z - r).norm(), 1e-9 * r.norm());
}

TEST(SparsifiedCgNormalEquations, SolvesARealJtJToItsTolerance) {
  EvaluatedNormalEquations e;
  ASSERT_TRUE(e.evaluated);
  CurvatureProblem& p = e.problem;
  const FreeParameters& free = e.free;
  const ResidualEvaluator& evaluator = e.evaluator;
  const ResidualEvaluator::NormalEquations& equations = e.equations;
  const int n = e.n;
  const Eigen::MatrixXd a = Dense(n, evaluator.column_starts(), evaluator.row_indices(), equations.jtj);
  const Eigen::Map<const Eigen::VectorXd> gradient(equations.gradient.data(), n);
  const Eigen::VectorXd rhs = -gradient;
  const Eigen::VectorXd exact = a.ldlt().solve(rhs);

  for (const double tolerance : {1e-2, 1e-8}) {
    internal::SparsifiedCgNormalEquations cg(tolerance, 500, 1);
    cg.SetPattern(n, evaluator.column_starts(), evaluator.row_indices(), evaluator.block_starts(),
                  internal::NarrowStencilBlockPairs(p.energies->problem(), free));
    Eigen::VectorXd d(n);
    const auto result = cg.Solve(equations.jtj.data(), rhs.data(), d.data());
    const double residual = (a * d - rhs).norm() / rhs.norm();
    std::printf("tolerance %.0e: %d CG iterations, relative residual %.3g (reported %.3g), "
                "|d - d_exact| / |d_exact| %.3g, rhs . d / rhs . d_exact %.4f\n",
                tolerance, result.iterations, residual, result.relative_residual,
                (d - exact).norm() / exact.norm(), rhs.dot(d) / rhs.dot(exact));
    ASSERT_TRUE(result.converged) << result.error;
    EXPECT_GE(result.iterations, 1);
    EXPECT_LE(residual, tolerance * (1 + 1e-6));
    EXPECT_NEAR(residual, result.relative_residual, 1e-6 * tolerance + 1e-12);
    EXPECT_GT(rhs.dot(d), 0.0);  // a descent direction of F
    if (tolerance < 1e-6) EXPECT_LE((d - exact).norm(), 1e-5 * exact.norm());
  }
  // The product it uses is A's.
  internal::SparsifiedCgNormalEquations cg(1e-2, 10, 1);
  cg.SetPattern(n, evaluator.column_starts(), evaluator.row_indices(), evaluator.block_starts(), {});
  Eigen::VectorXd y(n);
  cg.Multiply(equations.jtj.data(), rhs.data(), y.data());
  EXPECT_LE((y - a * rhs).norm(), 1e-12 * (a * rhs).norm());
}

SolverSummary SolveCurvatureProblem(SolverOptions options) {
  CurvatureProblem p;
  options.num_threads = 1;
  return Solve(p.energies->problem(), options, p.energies->Groups());
}

TEST(SparsifiedCgNormalEquations, DeformationConvergesToTheExactPathsEnergy) {
  SolverOptions exact;
  exact.max_iterations = 100;
  exact.function_tolerance = 1e-10;
  SolverOptions inexact = exact;
  inexact.linear_solver = SolverOptions::LinearSolver::kSparsifiedCg;
  inexact.sparsified_cg_tolerance = 1e-1;
  const SolverSummary a = SolveCurvatureProblem(exact);
  const SolverSummary b = SolveCurvatureProblem(inexact);
  int cg_iterations = 0, factorized = 0;
  for (const IterationReport& r : b.iterations_report) {
    cg_iterations += r.linear_iterations;
    factorized += r.factorized ? 1 : 0;
  }
  std::printf("exact: %d iterations (%s), F %.10g -> %.10g; sparsified CG (1e-1): %d iterations (%s), "
              "F %.10g, %d CG iterations, %d exact steps\n",
              a.iterations, a.termination.c_str(), a.initial_cost, a.final_cost, b.iterations,
              b.termination.c_str(), b.final_cost, cg_iterations, factorized);
  ASSERT_TRUE(a.converged) << a.termination;
  ASSERT_TRUE(b.converged) << b.termination;
  EXPECT_LT(a.final_cost, 0.5 * a.initial_cost);
  // Both stop at the same minimum: F within 1e-6 relative (the stopping tolerance is 1e-10 per
  // step, and a stop on 2.46 or 2.47 is only taken after an exact step).
  EXPECT_NEAR(b.final_cost, a.final_cost, 1e-6 * a.final_cost);
  EXPECT_GT(cg_iterations, 0);
  EXPECT_LT(factorized, b.iterations);  // some steps were solved by CG alone (6 of 30 here)
}

TEST(SparsifiedCgNormalEquations, FallsBackToTheExactSolveWhenCgIsOutOfBudget) {
  SolverOptions exact;
  exact.max_iterations = 5;
  SolverOptions inexact = exact;
  inexact.linear_solver = SolverOptions::LinearSolver::kSparsifiedCg;
  inexact.sparsified_cg_tolerance = 1e-14;
  inexact.sparsified_cg_max_iterations = 1;
  const SolverSummary a = SolveCurvatureProblem(exact);
  const SolverSummary b = SolveCurvatureProblem(inexact);
  ASSERT_EQ(a.iterations_report.size(), b.iterations_report.size());
  for (size_t k = 1; k < b.iterations_report.size(); ++k) {
    const IterationReport& r = b.iterations_report[k];
    EXPECT_TRUE(r.factorized) << "step " << k;
    // The first step tries its one CG iteration, then factorizes; after that failure every
    // step of the solve is exact without trying CG.
    EXPECT_EQ(r.linear_iterations, k == 1 ? 1 : 0) << "step " << k;
    // The fallback is the exact step: the same iterates as the exact path.
    EXPECT_EQ(r.cost, a.iterations_report[k].cost) << "step " << k;
    EXPECT_EQ(r.step_size, a.iterations_report[k].step_size) << "step " << k;
  }
  std::printf("5 steps, all factorized (the first after 1 CG iteration); F %.10g both\n", b.final_cost);
}

TEST(SparsifiedCgNormalEquations, OptionsAreValidated) {
  SolverOptions options;
  options.sparsified_cg_tolerance = 1.0;
  EXPECT_THROW(ValidateSolverOptions(options), Error);
  options.sparsified_cg_tolerance = 0.0;
  EXPECT_THROW(ValidateSolverOptions(options), Error);
  options.sparsified_cg_tolerance = 1e-2;
  options.sparsified_cg_max_iterations = 0;
  EXPECT_THROW(ValidateSolverOptions(options), Error);
  options.sparsified_cg_max_iterations = 1;
  EXPECT_NO_THROW(ValidateSolverOptions(options));
}

}  // namespace
}  // namespace formwork
