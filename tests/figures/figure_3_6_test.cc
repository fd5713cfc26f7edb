// SPDX-License-Identifier: MIT
// Thesis Fig. 3.6 and Sec. 3.4: the normal curvature of a sphere along a curve scaled, solved
// by Gauss-Newton with the conformal energy in its incircle virtual-subdivision form (3.21)
// and in the cotangent form (3.9). Both are the same MIPS energy, so they share one minimum;
// the thesis reports 9 iterations against 108, and a mean line-search step of 0.43 against
// 0.00027, because the six positive terms per face of 3.21 are closer to quadratic.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "figures_support.h"
#include "formwork/deformation.h"
#include "formwork/generators.h"
#include "formwork/selection.h"

namespace formwork {
namespace {

using figures::Plugins;

struct FormRun {
  DeformationResult result;
  std::vector<double> costs;  // F per iteration, iteration 0 first
  double mean_step = 0;
};

// The unit icosphere (642 vertices), normal curvature along the equator times 1.5, isometric
// preservation (k_conf = k_areal = 1). The cap z < -0.8 is fixed: with conformal and areal
// energies only, a sphere's deformation is defined up to rigid motions, and the fixed cap
// removes them (the thesis fixes vertices or adds k_pos, 3.3.2).
FormRun Solve(const std::string& form, int max_iterations) {
  const Mesh sphere = MakeIcosphere(1.0, 3);
  DeformationSetup setup;
  setup.weights.conformal = 1.0;
  setup.weights.areal = 1.0;
  setup.weights.conformal_form = form;
  setup.fixed = SelectVerticesBelowPlane(sphere, Eigen::Vector3d(0, 0, -0.8), Eigen::Vector3d::UnitZ());
  DeformationConstraint bend;
  bend.type = "normal_curvature";
  bend.label = "equator";
  bend.path = PlaneSection(sphere, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  bend.factor = 1.5;
  setup.constraints.push_back(bend);
  setup.solver.max_iterations = max_iterations;
  FormRun run;
  setup.solver.callback = [&run](const IterationReport& report) {
    run.costs.push_back(report.cost);
    return true;
  };
  run.result = Deform(sphere, setup, Plugins());
  const auto& reports = run.result.summary.iterations_report;
  for (size_t k = 1; k < reports.size(); ++k) run.mean_step += reports[k].step_size / (reports.size() - 1);
  return run;
}

// The first iteration at which F has made 99% of its way from F(x_0) down to `minimum`, or
// costs.size() if it never did.
int IterationsToConverge(const std::vector<double>& costs, double minimum) {
  for (size_t k = 0; k < costs.size(); ++k) {
    if (costs[k] - minimum <= 0.01 * (costs.front() - minimum)) return static_cast<int>(k);
  }
  return static_cast<int>(costs.size());
}

TEST(Figure3_6, VirtualSubdivisionConvergesInFewerIterations) {
  const FormRun incircle = Solve("incircle", 60);
  const FormRun cotangent = Solve("cotangent", 120);
  figures::Print("incircle (3.21)", incircle.result);
  figures::Print("cotangent (3.9)", cotangent.result);
  ASSERT_TRUE(incircle.result.positions.allFinite());
  ASSERT_TRUE(cotangent.result.positions.allFinite());
  // The same energy: its lowest value found stands for the common minimum.
  const double minimum = std::min(incircle.result.summary.final_cost, cotangent.result.summary.final_cost);
  const int n_incircle = IterationsToConverge(incircle.costs, minimum);
  const int n_cotangent = IterationsToConverge(cotangent.costs, minimum);
  std::cout << "iterations to 99% of the energy decrease: incircle " << n_incircle << ", cotangent "
            << (n_cotangent >= static_cast<int>(cotangent.costs.size()) ? "not within " : "")
            << (n_cotangent >= static_cast<int>(cotangent.costs.size()) ? cotangent.result.summary.iterations : n_cotangent)
            << " (thesis: 9 against 108); mean step size " << incircle.mean_step << " against " << cotangent.mean_step
            << " (thesis: 0.43 against 0.00027)\n";
  EXPECT_LT(incircle.result.constraints.at(0).relative_error, 0.01);
  EXPECT_LE(n_incircle, 15);
  EXPECT_LT(n_incircle, n_cotangent);
  EXPECT_GT(incircle.mean_step, 100 * cotangent.mean_step);
  // Measured: the cotangent form's line search takes steps of ~4e-4 and stalls far from the
  // target (33% off) where the incircle form meets it.
  EXPECT_GT(cotangent.result.constraints.at(0).relative_error, incircle.result.constraints.at(0).relative_error);
}

}  // namespace
}  // namespace formwork
