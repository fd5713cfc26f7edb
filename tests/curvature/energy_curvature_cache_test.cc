// SPDX-License-Identifier: MIT
// energy.curvature with the problem's per-evaluation cache (EvaluationCache, energy_support.h):
// the shared face areas, dihedral angles and tensors give the same residuals and Jacobians as
// each cost function computing its own stencil (to 1e-12), the cache follows every new point
// (a moved mesh, Gauss-Newton's line-search trial points, rejected ones included, and
// Levenberg-Marquardt's rejected steps), and a cost function called at a point the cache was
// not prepared for (as Ceres' GradientChecker does) computes its residual itself.
#include <ceres/cost_function.h>
#include <ceres/crs_matrix.h>
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "formwork/curvature_tensor.h"
#include "formwork/energy_support.h"
#include "formwork/generators.h"
#include "formwork/geometry.h"
#include "formwork/plugin_loader.h"
#include "formwork/solver.h"

namespace formwork {
namespace {

const PluginRegistry& Registry() {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  if (!registry.FindEnergyBlock("energy.curvature") || !registry.FindEnergyBlock("energy.conformal")) {
    ADD_FAILURE() << "energy.curvature or energy.conformal not loaded from "
                  << FORMWORK_PLUGIN_BUILD_DIR << ":\n"
                  << report.FailureSummary();
    std::abort();
  }
  return registry;
}

std::unique_ptr<EnergyBlock> MakeBlock(const char* id, const ParameterValues& given) {
  const EnergyBlockDescriptor& descriptor = *Registry().FindEnergyBlock(id);
  return descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, given));
}

Positions RandomDisplacement(int rows, double amplitude, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
  Positions d(rows, 3);
  for (int i = 0; i < rows; ++i) {
    for (int k = 0; k < 3; ++k) d(i, k) = uniform(generator);
  }
  return d;
}

// One problem over `positions`, with (cache != null) or without the per-evaluation cache.
struct Built {
  std::unique_ptr<EvaluationCache> cache;
  std::unique_ptr<ceres::Problem> problem;
};

Built Build(const Mesh& reference, Positions* positions, bool cached,
            const ParameterValues& curvature, double conformal_weight = 0,
            const EnergySelection& selection = {}) {
  Built built;
  ceres::Problem::Options options;
  if (cached) {
    built.cache = std::make_unique<EvaluationCache>(2);
    options.evaluation_callback = built.cache.get();
  }
  built.problem = std::make_unique<ceres::Problem>(options);
  EnergyContext context;
  context.reference = &reference;
  context.positions = positions->data();
  context.cache = built.cache.get();
  if (conformal_weight > 0) {
    MakeBlock("energy.conformal", {{"weight", conformal_weight}})->AddResiduals(context, built.problem.get());
  }
  context.selection = selection;
  MakeBlock("energy.curvature", curvature)->AddResiduals(context, built.problem.get());
  return built;
}

struct Values {
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
};

Values EvaluateAll(ceres::Problem& problem) {
  Values values;
  double cost = 0;
  EXPECT_TRUE(problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &values.residuals, nullptr,
                               &values.jacobian));
  return values;
}

// max |a - b| relative to max(1, max |b|).
double RelativeDifference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double difference = 0, size = 1;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    difference = std::max(difference, std::abs(a[i] - b[i]));
    size = std::max(size, std::abs(b[i]));
  }
  return difference / size;
}

TEST(EnergyCurvatureCache, CachedEvaluationsMatchUncachedAndFollowTheNewPoint) {
  const Mesh reference = MakeTorus(1.0, 0.4, 24, 12);
  for (double scale : {0.0, 2.0}) {
    const double edge = AverageEdgeLength(reference);
    Positions plain_x = reference.positions() + RandomDisplacement(reference.num_vertices(), 0.2 * edge, 3);
    Positions cached_x = plain_x;
    Built plain = Build(reference, &plain_x, false, {{"weight", 0.7}, {"scale", scale}});
    Built cached = Build(reference, &cached_x, true, {{"weight", 0.7}, {"scale", scale}});
    const int blocks = plain.problem->NumResidualBlocks();
    ASSERT_EQ(blocks, cached.problem->NumResidualBlocks());
    long refreshes = 0;
    for (unsigned point = 0; point < 3; ++point) {
      if (point > 0) {  // a new point: both meshes move the same way
        const Positions step = RandomDisplacement(reference.num_vertices(), 0.05 * edge, 10 + point);
        plain_x += step;
        cached_x += step;
      }
      const long hits = cached.cache->hits();
      const Values a = EvaluateAll(*plain.problem);
      const Values b = EvaluateAll(*cached.problem);
      const double residual_difference = RelativeDifference(b.residuals, a.residuals);
      const double jacobian_difference = RelativeDifference(b.jacobian.values, a.jacobian.values);
      std::printf("scale %.0f, point %u: %d blocks, cached - uncached: residuals %.2e, Jacobian "
                  "%.2e (relative); refreshes %ld, hits %ld, misses %ld\n",
                  scale, point, blocks, residual_difference, jacobian_difference,
                  cached.cache->refreshes(), cached.cache->hits(), cached.cache->misses());
      EXPECT_LE(residual_difference, 1e-12);
      EXPECT_LE(jacobian_difference, 1e-12);
      EXPECT_EQ(a.jacobian.cols, b.jacobian.cols);
      EXPECT_EQ(a.jacobian.rows, b.jacobian.rows);
      // Every block was answered from the cache, which was refreshed for this point.
      EXPECT_GT(cached.cache->refreshes(), refreshes);
      EXPECT_GE(cached.cache->hits() - hits, blocks);
      EXPECT_EQ(cached.cache->misses(), 0);
      refreshes = cached.cache->refreshes();
    }
  }
}

// Interval targets (a bound clamp) through the shared tensors: the same residuals and Jacobians,
// zero rows included, as without the cache.
TEST(EnergyCurvatureCache, CachedIntervalTargetsMatchUncached) {
  const Mesh reference = MakeTorus(1.0, 0.4, 24, 12);
  Positions plain_x = reference.positions() +
                      RandomDisplacement(reference.num_vertices(), 0.2 * AverageEdgeLength(reference), 21);
  Positions cached_x = plain_x;
  Mesh moved = reference;
  moved.SetPositions(plain_x);
  const PrincipalCurvatureField now = EstimatePrincipalCurvatures(moved);
  const int n = reference.num_vertices();
  // Alternately below, inside and above by 0.3 / length.
  Eigen::VectorXd lower(2 * n), upper(2 * n);
  for (int v = 0; v < n; ++v) {
    const double kappa[2] = {now.kappa1[v], now.kappa2[v]};
    for (int j = 0; j < 2; ++j) {
      const double offset = ((v + j) % 3 - 1) * 0.6;  // -0.6, 0, 0.6
      lower[2 * v + j] = kappa[j] - 0.3 + offset;
      upper[2 * v + j] = kappa[j] + 0.3 + offset;
    }
  }
  EnergySelection selection;
  selection.targets_per_element = &lower;
  selection.upper_targets_per_element = &upper;
  Built plain = Build(reference, &plain_x, false, {{"weight", 0.7}}, 0, selection);
  Built cached = Build(reference, &cached_x, true, {{"weight", 0.7}}, 0, selection);
  const Values a = EvaluateAll(*plain.problem);
  const Values b = EvaluateAll(*cached.problem);
  int zero = 0;
  for (double r : a.residuals) zero += r == 0.0 ? 1 : 0;
  std::printf("interval targets, cached - uncached: residuals %.2e, Jacobian %.2e; %d of %zu residuals zero\n",
              RelativeDifference(b.residuals, a.residuals), RelativeDifference(b.jacobian.values, a.jacobian.values),
              zero, a.residuals.size());
  EXPECT_EQ(zero, 2 * n / 3);
  EXPECT_LE(RelativeDifference(b.residuals, a.residuals), 1e-12);
  EXPECT_LE(RelativeDifference(b.jacobian.values, a.jacobian.values), 1e-12);
  EXPECT_EQ(cached.cache->misses(), 0);
}

// A cost function evaluated on parameters other than the prepared point (what GradientChecker
// and numeric differentiation do) must not return the cached values.
TEST(EnergyCurvatureCache, CostFunctionsAwayFromThePreparedPointComputeThemselves) {
  const Mesh reference = MakeTorus(1.0, 0.4, 18, 10);
  Positions x = reference.positions() +
                RandomDisplacement(reference.num_vertices(), 0.2 * AverageEdgeLength(reference), 5);
  Positions y = x;
  Built cached = Build(reference, &x, true, {});
  Built plain = Build(reference, &y, false, {});
  cached.cache->PrepareForEvaluation(true, true);
  std::vector<ceres::ResidualBlockId> cached_ids, plain_ids;
  cached.problem->GetResidualBlocks(&cached_ids);
  plain.problem->GetResidualBlocks(&plain_ids);
  double worst = 0;
  const long misses = cached.cache->misses();
  int probes = 0;
  for (size_t b = 0; b < cached_ids.size(); b += 7) {
    std::vector<double*> parameters;
    cached.problem->GetParameterBlocksForResidualBlock(cached_ids[b], &parameters);
    // A perturbed copy of the parameters: one coordinate of one vertex moved.
    std::vector<double> copy;
    for (double* p : parameters) copy.insert(copy.end(), p, p + 3);
    copy[3 * (b % parameters.size()) + b % 3] += 1e-4;
    std::vector<const double*> pointers;
    for (size_t l = 0; l < parameters.size(); ++l) pointers.push_back(copy.data() + 3 * l);
    std::vector<double> jacobian_a(6 * parameters.size()), jacobian_b(6 * parameters.size());
    std::vector<double*> ja, jb;
    for (size_t l = 0; l < parameters.size(); ++l) {
      ja.push_back(jacobian_a.data() + 6 * l);
      jb.push_back(jacobian_b.data() + 6 * l);
    }
    std::vector<double> ra(2), rb(2);
    ASSERT_TRUE(cached.problem->GetCostFunctionForResidualBlock(cached_ids[b])
                    ->Evaluate(pointers.data(), ra.data(), ja.data()));
    ASSERT_TRUE(plain.problem->GetCostFunctionForResidualBlock(plain_ids[b])
                    ->Evaluate(pointers.data(), rb.data(), jb.data()));
    worst = std::max({worst, RelativeDifference(ra, rb), RelativeDifference(jacobian_a, jacobian_b)});
    ++probes;
  }
  std::printf("%d perturbed evaluations: worst relative difference to the uncached cost %.2e, "
              "%ld computed by the cost function itself\n",
              probes, worst, cached.cache->misses() - misses);
  EXPECT_EQ(worst, 0.0);
  EXPECT_EQ(cached.cache->misses() - misses, probes);
}

// A handle pulled far enough that the line search halves and rejects trial points: with and
// without the cache, Gauss-Newton and Levenberg-Marquardt take the same steps.
TEST(EnergyCurvatureCache, SolversTakeTheSameStepsWithAndWithoutTheCache) {
  const Mesh reference = MakeTorus(1.0, 0.4, 24, 12);
  for (SolverOptions::Minimizer minimizer :
       {SolverOptions::Minimizer::kGaussNewton, SolverOptions::Minimizer::kLevenbergMarquardt}) {
    Positions start = reference.positions();
    std::vector<int> fixed;
    for (int v = 0; v < reference.num_vertices(); ++v) {
      if (start(v, 0) > 1.1) start(v, 2) += 0.6;  // the handle, moved up
      if (start(v, 0) > 1.1 || start(v, 0) < -1.1) fixed.push_back(v);
    }
    Positions plain_x = start, cached_x = start;
    Built plain = Build(reference, &plain_x, false, {{"weight", 1.0}}, 1.0);
    Built cached = Build(reference, &cached_x, true, {{"weight", 1.0}}, 1.0);
    for (int v : fixed) {
      plain.problem->SetParameterBlockConstant(plain_x.data() + 3 * v);
      cached.problem->SetParameterBlockConstant(cached_x.data() + 3 * v);
    }
    SolverOptions options;
    options.minimizer = minimizer;
    options.max_iterations = 12;
    const SolverSummary a = Solve(*plain.problem, options);
    const SolverSummary b = Solve(*cached.problem, options);
    int trials = 0, halved = 0;
    for (const IterationReport& r : a.iterations_report) {
      trials += r.line_search_evaluations;
      if (r.iteration > 0 && r.step_size < 1) ++halved;
    }
    std::printf("%s: %d iterations, F %.10g -> %.10g (cached: %d, %.10g); %d line-search trials, "
                "%d steps not full; cache refreshes %ld (with Jacobians %ld), hits %ld, misses %ld\n",
                b.minimizer.c_str(), a.iterations, a.initial_cost, a.final_cost, b.iterations,
                b.final_cost, trials, halved, cached.cache->refreshes(),
                cached.cache->jacobian_refreshes(), cached.cache->hits(), cached.cache->misses());
    ASSERT_EQ(a.iterations_report.size(), b.iterations_report.size());
    EXPECT_EQ(a.termination, b.termination);
    for (size_t k = 0; k < a.iterations_report.size(); ++k) {
      const IterationReport& ra = a.iterations_report[k];
      const IterationReport& rb = b.iterations_report[k];
      EXPECT_NEAR(rb.cost, ra.cost, 1e-10 * ra.cost) << k;
      EXPECT_EQ(rb.step_size, ra.step_size) << k;
      EXPECT_EQ(rb.line_search_evaluations, ra.line_search_evaluations) << k;
    }
    EXPECT_LE((cached_x - plain_x).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(cached.cache->misses(), 0);
    if (minimizer == SolverOptions::Minimizer::kGaussNewton) {
      EXPECT_GT(halved, 0) << "the case must exercise rejected line-search points";
      // One refresh per evaluated point: the initial one, every trial, every accepted iterate.
      EXPECT_GE(cached.cache->refreshes(), 1 + trials + a.iterations);
    }
  }
}

}  // namespace
}  // namespace formwork
