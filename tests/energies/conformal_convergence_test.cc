// SPDX-License-Identifier: MIT
// Why the incircle form (3.21) is the default: it is the same energy as the cotangent form
// (3.9), but its six positive terms per face suit the Gauss-Newton model, while the one sqrt
// residual per face of (3.9) does not (section 3.4: 9 against 108 iterations, mean step scale
// 0.43 against 0.00027 on the thesis's example). Measured with formwork::Solve (the thesis's
// Gauss-Newton) on a problem whose minimum is known exactly.
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "energy_test_support.h"
#include "formwork/generators.h"
#include "formwork/solver.h"

namespace formwork {
namespace {

struct Outcome {
  SolverSummary summary;
  Positions positions;
  double mean_step_size = 0;  // mean line-search alpha over the steps taken
};

std::vector<bool> BoundaryVertices(const Mesh& mesh) {
  std::vector<bool> boundary(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    boundary[v] = mesh.om().is_boundary(TriMesh::VertexHandle(v));
  }
  return boundary;
}

// Minimizes k_conf E_conf (in `form`) + k_areal E_areal, k = 1, over the interior vertices of
// `grid`, the boundary held at `start`.
Outcome Minimize(const std::string& form, const Mesh& grid, const Positions& start,
                 int max_iterations) {
  Outcome outcome;
  outcome.positions = start;
  ceres::Problem problem;
  const EnergyContext context = testing::MakeContext(&grid, outcome.positions.data());
  testing::MakeEnergyBlock(testing::LoadEnergyBlock("energy_conformal", "energy.conformal"),
                           {{"form", form}, {"weight", 1.0}})
      ->AddResiduals(context, &problem);
  testing::MakeEnergyBlock(testing::LoadEnergyBlock("energy_areal", "energy.areal"),
                           {{"weight", 1.0}})
      ->AddResiduals(context, &problem);
  const std::vector<bool> boundary = BoundaryVertices(grid);
  for (int v = 0; v < grid.num_vertices(); ++v) {
    if (boundary[v]) problem.SetParameterBlockConstant(outcome.positions.data() + 3 * v);
  }
  SolverOptions options;
  options.minimizer = SolverOptions::Minimizer::kGaussNewton;
  options.max_iterations = max_iterations;
  options.function_tolerance = 1e-12;
  outcome.summary = Solve(problem, options);
  double sum = 0;
  for (size_t i = 1; i < outcome.summary.iterations_report.size(); ++i) {
    sum += outcome.summary.iterations_report[i].step_size;
  }
  if (outcome.summary.iterations > 0) outcome.mean_step_size = sum / outcome.summary.iterations;
  return outcome;
}

void Print(const char* name, const Outcome& outcome, const Positions& minimizer, double minimum) {
  const SolverSummary& s = outcome.summary;
  std::cout << name << ": " << s.iterations << " Gauss-Newton iterations (" << s.termination
            << "), F " << s.initial_cost << " -> " << s.final_cost << " (minimum " << minimum
            << "), mean step size " << outcome.mean_step_size << ", largest vertex error "
            << (outcome.positions - minimizer).rowwise().norm().maxCoeff() << ", " << s.seconds
            << " s\n";
}

TEST(ConformalConvergence, IncircleFormConvergesWhereTheCotangentFormCrawls) {
  // A 12 x 12 plane grid with its boundary stretched by s = 1.5 and the interior lifted off the
  // plane at random. The minimum is the grid scaled by s: it is conformal (E_conf = 2, the
  // least value), and among surfaces with this boundary it has the least area, where the
  // convex A/A' + A'/A summed under a fixed total area is least with equal ratios s^2 (Jensen).
  // So F_min = 2 + (s - 1/s)^2 and the minimizer is unique.
  const double s = 1.5;
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 12, 12);
  const Positions rest = grid.positions();
  const Positions minimizer = s * rest;
  const double minimum = 2.0 + (s - 1 / s) * (s - 1 / s);
  const std::vector<bool> boundary = BoundaryVertices(grid);
  const Positions lift = testing::RandomDisplacement(grid.num_vertices(), 0.1, 5);
  Positions start = rest;
  for (int v = 0; v < grid.num_vertices(); ++v) {
    if (boundary[v]) start.row(v) = minimizer.row(v);
    else start(v, 2) += lift(v, 2);
  }

  const Outcome incircle = Minimize("incircle", grid, start, 100);
  const Outcome cotangent = Minimize("cotangent", grid, start, 100);
  Print("incircle (3.21) ", incircle, minimizer, minimum);
  Print("cotangent (3.9) ", cotangent, minimizer, minimum);
  RecordProperty("incircle_iterations", incircle.summary.iterations);
  RecordProperty("cotangent_iterations", cotangent.summary.iterations);
  RecordProperty("incircle_mean_step", std::to_string(incircle.mean_step_size));
  RecordProperty("cotangent_mean_step", std::to_string(cotangent.mean_step_size));

  EXPECT_TRUE(incircle.summary.converged) << incircle.summary.termination;
  EXPECT_LE(incircle.summary.iterations, 30);
  EXPECT_NEAR(incircle.summary.final_cost, minimum, 1e-9 * minimum);
  EXPECT_LT((incircle.positions - minimizer).rowwise().norm().maxCoeff(), 1e-5);
  EXPECT_GT(incircle.mean_step_size, 0.5);

  // The cotangent form, with the same budget, is still far from the minimum, its line search
  // halving almost every step down to a tiny fraction.
  EXPECT_GT(cotangent.summary.final_cost - minimum, 0.1);
  EXPECT_LT(cotangent.mean_step_size, 0.05);

  // Same energy, same minimum: started at the incircle solution, the cotangent form stays.
  const Outcome polished = Minimize("cotangent", grid, incircle.positions, 100);
  Print("cotangent from the incircle minimum", polished, minimizer, minimum);
  EXPECT_NEAR(polished.summary.initial_cost, incircle.summary.final_cost,
              1e-12 * incircle.summary.final_cost);
  EXPECT_NEAR(polished.summary.final_cost, minimum, 1e-9 * minimum);
  EXPECT_LT((polished.positions - minimizer).rowwise().norm().maxCoeff(), 1e-5);
}

}  // namespace
}  // namespace formwork
